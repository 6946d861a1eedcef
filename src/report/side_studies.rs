//! The two side studies' own numbers. The ideal-vs-DC study needs none beyond each run's
//! metrics (the report tabulates them side by side); the gyroscopic-sign study compares two
//! flights step by step, so it gets its measures here.

use super::experiments::{find, FlownRun, Law, Manoeuvre, Variant};
use serde::Serialize;

/// How much flying with the paper's printed gyroscopic sign changes a flight (spec A1).
///
/// The plant applies the physical gyroscopic torque `−Ω × h_rotors`. With the physical sign the
/// controller's cancellation term removes it; with the printed sign it has the opposite sign,
/// so the controller *adds* the same torque again: the attitude loop sees twice the
/// gyroscopic torque as an unmodelled disturbance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GyroComparison {
    /// STEP or HELIX.
    pub manoeuvre: Manoeuvre,
    /// BSMC or fuzzy BSMC.
    pub law: Law,
    /// Largest gyroscopic torque `Jr·|Σ s_i ω_i|·|Ω_xy|` in the physical-sign flight, N·m.
    pub peak_gyro_torque_nm: f64,
    /// Largest commanded roll/pitch torque `l·max(|U2|, |U3|)` in that flight, N·m.
    pub peak_attitude_torque_nm: f64,
    /// Largest |φ_paper − φ_physical|, rad.
    pub max_roll_difference_rad: f64,
    /// Largest |θ_paper − θ_physical|, rad.
    pub max_pitch_difference_rad: f64,
    /// Largest distance between the two flights' positions at the same instant, m.
    pub max_position_difference_m: f64,
    /// Position RMS error over the error window, physical then paper sign, m.
    pub position_rms_m: [f64; 2],
    /// Largest settling time over the axes (STEP only), physical then paper sign, s.
    pub worst_settling_s: [Option<f64>; 2],
}

impl GyroComparison {
    /// Compares the main flight of `(m, law)` with its paper-sign twin.
    pub fn from_runs(runs: &[FlownRun], m: Manoeuvre, law: Law) -> Option<Self> {
        let physical = find(runs, m, law, Variant::Main)?;
        let paper = find(runs, m, law, Variant::PaperGyro)?;
        let mut peak_gyro: f64 = 0.0;
        let mut peak_att: f64 = 0.0;
        for r in &physical.log.records {
            let h: f64 = r
                .rotor_speeds
                .iter()
                .zip(&physical.spins)
                .map(|(w, s)| s * w)
                .sum();
            let torque = physical.rotor_inertia * h.abs() * r.omega_b.xy().norm();
            peak_gyro = peak_gyro.max(torque);
            peak_att =
                peak_att.max(physical.arm_length * r.command.u[1].abs().max(r.command.u[2].abs()));
        }
        let (mut droll, mut dpitch, mut dpos): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for (a, b) in paper.log.records.iter().zip(&physical.log.records) {
            droll = droll.max((a.euler.x - b.euler.x).abs());
            dpitch = dpitch.max((a.euler.y - b.euler.y).abs());
            dpos = dpos.max((a.p_w - b.p_w).norm());
        }
        let worst_settling = |r: &FlownRun| {
            let mm = &r.summary.metrics;
            [mm.x, mm.y, mm.z, mm.psi]
                .iter()
                .map(|a| a.settling_time_s)
                .try_fold(0.0f64, |acc, s| s.map(|s| acc.max(s)))
        };
        let settling = match m {
            Manoeuvre::Step => [worst_settling(physical), worst_settling(paper)],
            Manoeuvre::Helix => [None, None],
        };
        Some(Self {
            manoeuvre: m,
            law,
            peak_gyro_torque_nm: peak_gyro,
            peak_attitude_torque_nm: peak_att,
            max_roll_difference_rad: droll,
            max_pitch_difference_rad: dpitch,
            max_position_difference_m: dpos,
            position_rms_m: [physical, paper]
                .map(|r| r.summary.metrics.position_rms_error.unwrap_or(f64::NAN)),
            worst_settling_s: settling,
        })
    }
}
