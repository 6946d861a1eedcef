//! The paper reproduction end to end: flies every experiment of `quadlab paper` and asserts
//! the numbers its verdicts are computed from, so a regression in either controller (or in the
//! chattering measurement) fails here, not only in a report nobody reads.

use quadlab::report::{
    find, run_paper_with, Law, Manoeuvre, PaperOptions, Variant, README_FIGURES,
    README_SECTION_FILE,
};

#[test]
fn paper_experiments_bear_out_the_papers_claims() -> anyhow::Result<()> {
    let dir = tempfile::tempdir()?;
    let mut opts = PaperOptions::new(dir.path().join("paper"));
    opts.csv = false;
    opts.readme_figures_dir = Some(dir.path().join("readme"));
    let report = run_paper_with(&opts)?;
    println!(
        "{} flights in {:.1} s, everything in {:.1} s",
        report.runs.len(),
        report.flight_wall_time_s,
        report.wall_time_s
    );

    assert_eq!(report.verdict_inputs.len(), 2);
    for v in &report.verdict_inputs {
        let m = v.manoeuvre.title();
        // BSMC chatters: U1 and every rotor speed.
        assert!(v.bsmc_u1_tv_per_s >= 100.0, "{m}: {v:?}");
        assert!(v.bsmc_u1_hf_fraction >= 0.5, "{m}: {v:?}");
        assert!(v.bsmc_min_rotor_tv_per_s >= 100.0, "{m}: {v:?}");
        // Fuzzy BSMC suppresses it by at least 100× on U1..U4 and every rotor speed.
        for (i, r) in v.u_tv_ratio.iter().enumerate() {
            assert!(*r >= 100.0, "{m}: U{} ratio {r}", i + 1);
        }
        assert!(v.min_rotor_tv_ratio >= 100.0, "{m}: {v:?}");
        for (law, axes) in Law::ALL.iter().zip(&v.axes) {
            match v.manoeuvre {
                Manoeuvre::Step => {
                    for (k, a) in axes.iter().enumerate() {
                        let settle = a.settling_time_s.unwrap_or(f64::INFINITY);
                        let over = a.overshoot_percent.unwrap_or(f64::INFINITY);
                        let fin = a.final_error.map_or(f64::INFINITY, f64::abs);
                        assert!(settle < 5.0, "{law:?} axis {k}: settling {settle}");
                        assert!(over < 5.0, "{law:?} axis {k}: overshoot {over}");
                        assert!(fin < 0.01, "{law:?} axis {k}: final error {fin}");
                    }
                }
                Manoeuvre::Helix => {}
            }
        }
        if v.manoeuvre == Manoeuvre::Helix {
            for rms in v.position_rms_m {
                assert!(rms < 0.05, "HELIX position RMS {rms}");
            }
        }
    }
    assert!(
        report.verdicts.iter().all(|v| v.holds),
        "{:#?}",
        report.verdicts
    );

    // Side studies ran and say something physical: ideal actuators pass the switching to the
    // rotors unfiltered (BSMC rotor TV/s far above the DC-motor one), the tracking barely
    // changes; the paper's gyro sign changes the fuzzy STEP flight by millimetres only.
    for law in Law::ALL {
        let dc = find(&report.runs, Manoeuvre::Step, law, Variant::Main);
        let ideal = find(&report.runs, Manoeuvre::Step, law, Variant::IdealMotors);
        let (Some(dc), Some(ideal)) = (dc, ideal) else {
            panic!("missing STEP runs for {law:?}");
        };
        let (a, b) = (
            dc.summary.metrics.position_rms_error.unwrap_or(f64::NAN),
            ideal.summary.metrics.position_rms_error.unwrap_or(f64::NAN),
        );
        assert!((a - b).abs() < 0.05 * a, "{law:?}: DC {a} vs ideal {b}");
    }
    let (Some(dc), Some(ideal)) = (
        find(&report.runs, Manoeuvre::Step, Law::Bsmc, Variant::Main),
        find(
            &report.runs,
            Manoeuvre::Step,
            Law::Bsmc,
            Variant::IdealMotors,
        ),
    ) else {
        panic!("missing BSMC STEP runs");
    };
    assert!(ideal.chattering.min_rotor_tv_per_s() > 10.0 * dc.chattering.max_rotor_tv_per_s());
    assert_eq!(report.gyro.len(), 4);
    for g in &report.gyro {
        assert!(g.peak_gyro_torque_nm > 0.0 && g.peak_gyro_torque_nm < g.peak_attitude_torque_nm);
        assert!(g.max_position_difference_m < 0.02, "{g:?}");
    }

    // The report and every figure exist, in both formats.
    let text = std::fs::read_to_string(&report.report_path)?;
    assert!(text.contains("## Verdicts") && text.contains("Side study 2"));
    assert!(report.figures.len() >= 13, "{}", report.figures.len());
    for f in &report.figures {
        for ext in ["png", "svg"] {
            let path = opts.out_dir.join(format!("{}.{ext}", f.stem));
            let len = std::fs::metadata(&path)?.len();
            assert!(len > 10_000, "{} is only {len} bytes", path.display());
            println!("figure {} ({len} bytes): {}", path.display(), f.caption);
        }
        assert!(text.contains(&format!("({}.png)", f.stem)));
    }
    let readme = dir.path().join("readme");
    for stem in README_FIGURES {
        assert!(readme.join(format!("{stem}.png")).is_file(), "{stem}");
    }
    assert!(std::fs::read_to_string(readme.join(README_SECTION_FILE))?.contains("| claim |"));
    Ok(())
}
