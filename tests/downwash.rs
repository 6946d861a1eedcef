//! Downwash (issue 13): a Crazyflie-sized vehicle (gym-pybullet-drones' cf2x) hovering 0.2–0.5 m
//! straight below another loses thrust to the upper one's wake, and the upper one feels nothing;
//! the loss matches published Crazyflie measurements within ±1 gram-force; the tick matches the
//! model's closed form (down into the near field, where the disc's area matters), rotor by
//! rotor (each at its own hub's distance from the wake's axis); the loss falls away to the side;
//! the wake's air drags a body with drag downward; with downwash off nothing changes.
//!
//! **The published numbers** (see [`published_downwash_gf`]) are Shi et al. (2020,
//! "Neural-Swarm", ICRA, arXiv:2003.02992) Fig. 3, the downwash force on a 34 g Crazyflie 2.0
//! hovering under another, as read off that figure by Huang et al. in their simulator
//! quad-swarm-rl (github.com/Zhehui-Huang/quad-swarm-rl, `gym_art/quadrotor_multi/aerodynamics/
//! downwash.py`, commit 43d4df99): "quadrotor weights: 34 grams; 0.5 m, force = 4 grams; 0.4 m,
//! force = 6 grams; 0.3 m, force = 8 grams; 0.2 m, force = 10 grams". That is a reading of a
//! published measurement to the gram, not the paper's raw data (whose text could not be read
//! from here). The defaults B = 1.6, S = 0.4, κ = 1/3 were fitted to these four points (the
//! textbook far-field jet, B = 5.8 and S = 0.094, gives 8.2, 8.2, 10.0, 10.5 gf: more than 1 gf
//! off at every depth), so this checks the fit and the tick that applies it, not an independent
//! prediction.

use quadlab::scenario::parse_scenario;
use quadlab::sim::Flight;
use quadlab::telemetry::{ForVehicle, MemoryRecorder, Recorder};
use std::f64::consts::{LN_2, PI};
use std::path::Path;

const G: f64 = quadlab::STANDARD_GRAVITY;
const MASS_KG: f64 = 0.027;
/// `<properties prop_radius="2.31348e-2">` of cf2x.urdf (it has no rotor collision cylinder).
const ROTOR_RADIUS_M: f64 = 2.31348e-2;
/// Hubs at (±0.028, ±0.028, 0) from the centre of mass.
const HUB_OFFSET_M: f64 = 0.028 * std::f64::consts::SQRT_2;

/// The Neural-Swarm vehicle's mass (Huang et al.'s reading, above), kg.
const NEURAL_SWARM_MASS_KG: f64 = 0.034;

/// (depth below the upper vehicle's centre of mass m, downwash force on the lower vehicle gf):
/// Shi et al. 2020 Fig. 3 as read by Huang et al. (module doc).
fn published_downwash_gf() -> [(f64, f64); 4] {
    [(0.2, 10.0), (0.3, 8.0), (0.4, 6.0), (0.5, 4.0)]
}

fn two_crazyflies(below_m: f64, aside_m: f64, downwash: bool) -> String {
    two_crazyflies_of(MASS_KG, below_m, aside_m, downwash)
}

/// Two cf2x of `mass_kg` each (the airframe's 27 g scaled as a mass mismatch of the plant, so
/// both start at that mass's hover rotor speed), the lower `below_m` under the upper and
/// `aside_m` to its side.
fn two_crazyflies_of(mass_kg: f64, below_m: f64, aside_m: f64, downwash: bool) -> String {
    let root = env!("CARGO_MANIFEST_DIR");
    let physics = match downwash {
        true => format!("[physics.downwash]\nrotor_radius_m = {ROTOR_RADIUS_M}\n"),
        false => String::new(),
    };
    let mismatch = match mass_kg == MASS_KG {
        true => String::new(),
        false => format!("[mismatch]\nmass = {}\n", mass_kg / MASS_KG),
    };
    format!(
        r#"name = "stack"
duration_s = 0.01
seed = 1

[airframe]
model = "{root}/models/third_party/gym_pybullet_drones/cf2x.urdf"
sidecar = "{root}/models/third_party/gym_pybullet_drones/cf2x.sidecar.toml"

[motors]
kind = "ideal"

[controller]
kind = "fuzzy_bsmc"

{physics}
{mismatch}
[[vehicle]]
name = "upper"
initial = {{ position = [0.0, 0.0, 1.5] }}
reference = {{ kind = "hover", p_w = [0.0, 0.0, 1.5] }}

[[vehicle]]
name = "lower"
initial = {{ position = [{aside_m}, 0.0, {z}] }}
reference = {{ kind = "hover", p_w = [{aside_m}, 0.0, {z}] }}
"#,
        z = 1.5 - below_m
    )
}

/// Total rotor thrust of (upper, lower) at t = 0, both at their hover rotor speed, N.
fn thrusts_at_start(text: &str) -> (f64, f64) {
    let (upper, lower) = rotor_thrusts_at_start(text);
    (upper.iter().sum(), lower.iter().sum())
}

/// The model's closed form for this pair with its defaults: the loss on four rotors each
/// `HUB_OFFSET_M` off the wake's axis, `below_m` under the upper centre of mass, N.
fn closed_form_loss_n(below_m: f64) -> f64 {
    closed_form_loss_with(MASS_KG, below_m, 1.6, 0.4)
}

/// [`closed_form_loss_n`] for vehicles of `mass_kg` with decay constant `b`, spreading rate `s`.
fn closed_form_loss_with(mass_kg: f64, below_m: f64, b: f64, s: f64) -> f64 {
    let wake = Wake::of(mass_kg, ROTOR_RADIUS_M, below_m, b, s);
    4.0 * wake.rotor_loss_n(HUB_OFFSET_M)
}

/// The closed form of the upper vehicle's wake `below_m` under it: a four-rotor hovering vehicle
/// of `mass_kg` with rotors of `radius_m` (the model's round jet, Downwash's doc).
struct Wake {
    /// Thrust of one rotor at hover, N, and its own induced velocity, m/s.
    rotor_n: f64,
    v_h: f64,
    /// Speed on the wake's axis, m/s, and its half-width there, m.
    centre: f64,
    r_half: f64,
}

impl Wake {
    fn of(mass_kg: f64, radius_m: f64, below_m: f64, b: f64, s: f64) -> Wake {
        let rho = 1.225;
        let rotor_n = mass_kg * G / 4.0;
        let area = PI * radius_m * radius_m;
        let v_h = (rotor_n / (2.0 * rho * area)).sqrt();
        // The whole vehicle's disc (4A, 4 rotors' thrust) has the same induced velocity.
        let u0 = 2.0 * v_h;
        let d0 = (2.0 * 4.0 * area / PI).sqrt();
        Wake {
            rotor_n,
            v_h,
            centre: u0 * (b * d0 / below_m).min(1.0),
            r_half: (s * below_m).max(d0 / 2.0),
        }
    }

    /// Downward air speed `r_m` off the wake's axis, m/s.
    fn speed(&self, r_m: f64) -> f64 {
        self.centre * (-LN_2 * (r_m / self.r_half).powi(2)).exp()
    }

    /// Thrust lost by one rotor of the lower vehicle whose hub is `r_m` off the axis (κ = 1/3).
    fn rotor_loss_n(&self, r_m: f64) -> f64 {
        self.rotor_n * self.speed(r_m) / (3.0 * self.v_h)
    }
}

fn gram_force(n: f64) -> f64 {
    n / G * 1000.0
}

/// The downwash force on a 34 g cf2x hovering 0.2, 0.3, 0.4 and 0.5 m under another is within
/// ±1 gf of the published figures ([`published_downwash_gf`]): 10.0, 7.3, 5.7, 4.6 gf for 10,
/// 8, 6, 4. The force is the lower vehicle's thrust loss (the cf2x has no body drag, so the
/// wake's air moving past its body adds nothing: asserted below).
#[test]
fn a_crazyflie_under_another_feels_the_published_downwash_within_one_gram_force() {
    let airframe = quadlab::airframe::load_airframe(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("models/third_party/gym_pybullet_drones/cf2x.urdf"),
        Some(
            &Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("models/third_party/gym_pybullet_drones/cf2x.sidecar.toml"),
        ),
    )
    .unwrap()
    .model;
    assert_eq!(airframe.aero.translational_drag, nalgebra::Vector3::zeros());
    let mut worst: f64 = 0.0;
    for (below_m, published) in published_downwash_gf() {
        let text = two_crazyflies_of(NEURAL_SWARM_MASS_KG, below_m, 0.0, true);
        let (upper, lower) = thrusts_at_start(&text);
        let weight = NEURAL_SWARM_MASS_KG * G;
        assert!((upper / weight - 1.0).abs() < 1e-9, "{upper} vs {weight}");
        let ours = gram_force(upper - lower);
        let textbook = gram_force(closed_form_loss_with(
            NEURAL_SWARM_MASS_KG,
            below_m,
            5.8,
            0.094,
        ));
        println!(
            "34 g cf2x {below_m:.1} m under another: downwash {ours:.2} gf, published              {published:.0} gf (far-field jet constants would give {textbook:.2} gf)"
        );
        worst = worst.max((ours - published).abs());
        assert!(
            (ours - published).abs() <= 1.0,
            "{below_m} m: {ours:.2} gf vs the published {published} gf"
        );
    }
    println!("largest difference from the published figures: {worst:.2} gf");
}

#[test]
fn a_crazyflie_below_another_loses_the_closed_form_thrust_and_the_upper_one_none() {
    let hover_n = MASS_KG * G;
    // 0.08 m is the near field, where the jet is still as wide as the vehicle's disc and its
    // core at the full 2·v_h: only there does the disc's area matter (farther down the centre
    // speed u0·B·d0/Δz depends on the thrust alone, not on the area).
    for below_m in [0.08, 0.2, 0.3, 0.4, 0.5] {
        let (upper, lower) = thrusts_at_start(&two_crazyflies(below_m, 0.0, true));
        // The upper vehicle is above every wake: it makes its hover thrust exactly.
        assert!((upper / hover_n - 1.0).abs() < 1e-9, "{upper} vs {hover_n}");
        let loss = upper - lower;
        let expected = closed_form_loss_n(below_m);
        println!(
            "cf2x {below_m:.2} m below another: thrust loss {:.2} gf of a {:.1} gf weight \
             (closed form {:.2} gf)",
            gram_force(loss),
            gram_force(hover_n),
            gram_force(expected)
        );
        assert!((loss / expected - 1.0).abs() < 1e-9, "{loss} vs {expected}");
        // A downward push, a sizeable fraction of the weight but well within the thrust margin
        // (T/W = 2.25).
        assert!(loss > 0.1 * hover_n && loss < 0.5 * hover_n, "{loss}");
    }
}

#[test]
fn the_wake_falls_away_to_the_side_and_off_means_no_loss_at_all() {
    let (_, below) = thrusts_at_start(&two_crazyflies(0.3, 0.0, true));
    let (upper, aside) = thrusts_at_start(&two_crazyflies(0.3, 0.3, true));
    let loss_aside = upper - aside;
    println!(
        "0.3 m below: loss {:.3} gf straight under, {:.2e} gf 0.3 m to the side",
        gram_force(upper - below),
        gram_force(loss_aside)
    );
    // The fitted wake is r½ = S·Δz = 0.12 m wide at 0.3 m down: 0.3 m aside (2.5 r½, the
    // hubs 0.26–0.34 m off its axis) is the far tail of its Gaussian, a few per cent at most.
    let loss_below = upper - below;
    assert!(
        loss_aside > 0.0 && loss_aside < 0.05 * loss_below,
        "{loss_aside} vs {loss_below}"
    );
    let (upper, lower) = thrusts_at_start(&two_crazyflies(0.3, 0.0, false));
    assert_eq!(upper, lower, "without downwash both make the same thrust");
}

/// Each rotor of a vehicle beside the wake's axis loses what the wake's speed at its own hub
/// takes: the lower cf2x 0.1 m to the side of the upper one's axis, 0.3 m under it, has two
/// rotors 0.077 m and two 0.131 m off the axis (the wake is r½ = 0.12 m wide there), and each
/// loses the closed form at its own distance — the inner pair 1.7 times the outer's loss.
#[test]
fn each_rotor_loses_the_wake_at_its_own_hub() {
    let (below_m, aside_m) = (0.3, 0.1);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let airframe = quadlab::airframe::load_airframe(
        &root.join("models/third_party/gym_pybullet_drones/cf2x.urdf"),
        Some(&root.join("models/third_party/gym_pybullet_drones/cf2x.sidecar.toml")),
    )
    .unwrap()
    .model;
    let text = two_crazyflies(below_m, aside_m, true);
    let (upper, lower) = rotor_thrusts_at_start(&text);
    let wake = Wake::of(MASS_KG, ROTOR_RADIUS_M, below_m, 1.6, 0.4);
    let mut inner = Vec::new();
    let mut outer = Vec::new();
    for (i, rotor) in airframe.rotors.iter().enumerate() {
        // The lower vehicle flies level with zero yaw: its hub is at (aside + x_b, y_b).
        let r_m = (rotor.p_b.xy() + nalgebra::Vector2::new(aside_m, 0.0)).norm();
        let loss = upper[i] - lower[i];
        let expected = wake.rotor_loss_n(r_m);
        println!(
            "rotor {i} at {:?} m (body), {r_m:.3} m off the wake's axis: loss {:.3} gf (closed \
             form {:.3} gf)",
            rotor.p_b.xy().as_slice(),
            gram_force(loss),
            gram_force(expected)
        );
        assert!(
            (loss / expected - 1.0).abs() < 1e-9,
            "rotor {i}: {loss} vs {expected}"
        );
        match r_m < aside_m {
            true => inner.push(loss),
            false => outer.push(loss),
        }
    }
    assert_eq!((inner.len(), outer.len()), (2, 2));
    assert!(inner.iter().all(|&i| outer.iter().all(|&o| i > 1.5 * o)));
}

/// The wake is air moving down past the lower vehicle's body too: with body drag, it pushes the
/// body down by K_ft,z · w, w the wake's speed at the centre of mass. Two paper airframes (rotor
/// radius 0.1 m from their collision cylinders) 0.5 m apart, flown twice with the plant's drag
/// doubled once: after the first 1 ms step the lower one is slower by exactly the extra drag's
/// impulse, K_ft,z·w·dt/m downward, and the upper one (above every wake) not at all.
#[test]
fn the_wake_drags_the_lower_body_down() {
    let below_m = 0.5;
    let text = |drag_factor: f64| {
        let root = env!("CARGO_MANIFEST_DIR");
        format!(
            r#"name = "paper_stack"
duration_s = 0.01
seed = 1
[airframe]
model = "{root}/models/zeghlache_quadrotor.urdf"
[physics]
rate_hz = 1000.0
[physics.downwash]
[rates]
log_hz = 1000.0
[motors]
kind = "ideal"
[controller]
kind = "fuzzy_bsmc"
[mismatch]
translational_drag = {drag_factor}
[[vehicle]]
name = "upper"
initial = {{ position = [0.0, 0.0, 2.0] }}
reference = {{ kind = "hover", p_w = [0.0, 0.0, 2.0] }}
[[vehicle]]
name = "lower"
initial = {{ position = [0.0, 0.0, {z}] }}
reference = {{ kind = "hover", p_w = [0.0, 0.0, {z}] }}
"#,
            z = 2.0 - below_m
        )
    };
    let velocities = |drag_factor: f64| {
        let logs = fly_steps(&text(drag_factor), 2);
        [logs[0][1].v_w, logs[1][1].v_w]
    };
    let [upper_1, lower_1] = velocities(1.0);
    let [upper_2, lower_2] = velocities(2.0);
    let airframe = quadlab::airframe::load_airframe(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("models/zeghlache_quadrotor.urdf"),
        None,
    )
    .unwrap()
    .model;
    let kft_z = airframe.aero.translational_drag.z;
    let wake = Wake::of(airframe.mass_kg, 0.1, below_m, 1.6, 0.4);
    let w = wake.speed(0.0);
    let expected = -kft_z * w * 1e-3 / airframe.mass_kg;
    let dv = lower_2 - lower_1;
    println!(
        "wake {w:.3} m/s at the lower body: extra drag's velocity change {:.4e} m/s in 1 ms \
         (K_ft,z·w·dt/m = {expected:.4e})",
        dv.z
    );
    assert!(dv.z < 0.0, "the wake pushes the body down: {dv:?}");
    assert!(
        (dv.z / expected - 1.0).abs() < 1e-3,
        "{} vs {expected}",
        dv.z
    );
    assert!(dv.xy().norm() < 1e-12 * dv.z.abs(), "{dv:?}");
    assert_eq!(upper_1, upper_2, "the upper body is above every wake");
}

/// Per-rotor thrusts of (upper, lower) at t = 0, N.
fn rotor_thrusts_at_start(text: &str) -> (Vec<f64>, Vec<f64>) {
    let logs = fly_steps(text, 1);
    (logs[0][0].thrusts.to_vec(), logs[1][0].thrusts.to_vec())
}

/// The records of both vehicles over the first `steps` physics steps.
fn fly_steps(text: &str, steps: usize) -> [Vec<quadlab::telemetry::StepRecord>; 2] {
    let sc = parse_scenario(text, Path::new("downwash_test.toml"), &[]).expect("scenario loads");
    let mut flight = Flight::new(sc.flight(1).unwrap()).unwrap();
    let mut upper = ForVehicle {
        vehicle: 0,
        inner: MemoryRecorder::new(),
    };
    let mut lower = ForVehicle {
        vehicle: 1,
        inner: MemoryRecorder::new(),
    };
    for _ in 0..steps {
        let mut recorders: [&mut dyn Recorder; 2] = [&mut upper, &mut lower];
        flight.step(&mut recorders).unwrap();
    }
    [
        upper.inner.log().records.clone(),
        lower.inner.log().records.clone(),
    ]
}
