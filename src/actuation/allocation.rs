//! The allocation matrix between rotor speeds squared and the paper's inputs (U1..U4), computed
//! from rotor geometry and spin, and its inverse (the mixer).

use crate::airframe::AirframeModel;
use crate::types::{RotorVec, MAX_ROTORS};
use nalgebra::DMatrix;

/// A rotor layout that cannot produce all four of U1..U4 independently.
#[derive(Debug, thiserror::Error)]
#[error("{airframe}: the rotors cannot produce thrust, roll, pitch and yaw independently (allocation rank {rank} < 4){hint}")]
pub struct AllocationError {
    /// Airframe name.
    pub airframe: String,
    /// Rank found.
    pub rank: usize,
    /// What is probably wrong.
    pub hint: String,
}

/// `U = M · ω²`: rows U1 (thrust along body z, N), U2 = τx/l (N), U3 = τy/l (N), U4 = τz (N·m);
/// one column per rotor. For the paper's airframe this is (14).
#[derive(Clone, Debug, PartialEq)]
pub struct AllocationMatrix {
    /// 4 × N.
    pub matrix: DMatrix<f64>,
    /// The arm `l` used to scale the torque rows, m.
    pub arm_m: f64,
}

impl AllocationMatrix {
    /// Builds `M` from the airframe's rotor positions, axes and spins.
    pub fn from_airframe(airframe: &AirframeModel) -> AllocationMatrix {
        let (b, d) = (airframe.rotor.lift_b, airframe.rotor.drag_d);
        let arm_m = airframe.arm_length();
        let n = airframe.rotors.len();
        let mut matrix = DMatrix::zeros(4, n);
        for (i, r) in airframe.rotors.iter().enumerate() {
            let force_per_w2 = r.axis_b.into_inner() * b;
            let torque_per_w2 =
                r.p_b.cross(&force_per_w2) - r.axis_b.into_inner() * (r.spin.sign() * d);
            matrix[(0, i)] = force_per_w2.z;
            matrix[(1, i)] = torque_per_w2.x / arm_m;
            matrix[(2, i)] = torque_per_w2.y / arm_m;
            matrix[(3, i)] = torque_per_w2.z;
        }
        AllocationMatrix { matrix, arm_m }
    }
}

/// What the mixer asked for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MixerOutput {
    /// Wanted rotor speeds, rad/s.
    pub speeds: RotorVec,
    /// Rotors whose ω² came out negative and were clipped to 0 in this call.
    pub clipped: usize,
}

/// The inverse allocation: U1..U4 → ω_i (minimum-norm for more than four rotors).
#[derive(Clone, Debug)]
pub struct Mixer {
    allocation: AllocationMatrix,
    inverse: DMatrix<f64>,
}

impl Mixer {
    /// Builds the mixer; refuses layouts without independent authority on all four inputs.
    pub fn new(airframe: &AirframeModel) -> Result<Mixer, AllocationError> {
        let allocation = AllocationMatrix::from_airframe(airframe);
        let svd = allocation.matrix.clone().svd(true, true);
        let smax = svd.singular_values.max();
        let rank = svd
            .singular_values
            .iter()
            .filter(|&&s| s > 1e-9 * smax)
            .count();
        if rank < 4 {
            let spins: Vec<f64> = airframe.rotors.iter().map(|r| r.spin.sign()).collect();
            let hint = if spins.iter().all(|&s| s == spins[0]) {
                ": every rotor spins the same way, so there is no yaw authority".to_string()
            } else {
                String::new()
            };
            return Err(AllocationError {
                airframe: airframe.name.clone(),
                rank,
                hint,
            });
        }
        let inverse = svd
            .pseudo_inverse(1e-12 * smax)
            .map_err(|_| AllocationError {
                airframe: airframe.name.clone(),
                rank,
                hint: String::new(),
            })?;
        Ok(Mixer {
            allocation,
            inverse,
        })
    }

    /// The forward matrix.
    pub fn allocation(&self) -> &AllocationMatrix {
        &self.allocation
    }

    /// Wanted rotor speeds for `u = [U1, U2, U3, U4]`; negative ω² are clipped to 0 and counted.
    ///
    /// Runs at the control rate, so the product is written out: `DMatrix * Vector4` would
    /// allocate its result on every call. The sum runs over U1..U4 in order, as nalgebra's
    /// product does, so the speeds are bitwise what they were.
    pub fn speeds(&self, u: &[f64; 4]) -> MixerOutput {
        let mut out = MixerOutput::default();
        for i in 0..self.inverse.nrows().min(MAX_ROTORS) {
            let mut v = 0.0;
            for (j, uj) in u.iter().enumerate() {
                v += self.inverse[(i, j)] * uj;
            }
            if v < 0.0 || !v.is_finite() {
                out.clipped += 1;
                out.speeds.push(0.0);
            } else {
                out.speeds.push(v.sqrt());
            }
        }
        out
    }

    /// U1..U4 produced by rotor speeds `omega` (the forward map).
    pub fn inputs(&self, omega: &[f64]) -> [f64; 4] {
        let mut u = [0.0; 4];
        for (i, w) in omega.iter().enumerate() {
            for (row, ui) in u.iter_mut().enumerate() {
                *ui += self.allocation.matrix[(row, i)] * w * w;
            }
        }
        u
    }
}
