//! Test-only plant: the paper's simplified model (13)/(32), written from the spec independently
//! of the controller's [`ModelTerms`].

use nalgebra::Vector3;

use super::model::{GyroSign, NominalModel};
use crate::types::{RotorVec, SensedState};

/// The 12-state right-hand side of (13), in the state order of (31), with thrust differences and
/// yaw torque `u = [U1, U2, U3, U4]` and rotor net speed Ω̄. `gyro` selects the gyroscopic sign
/// (physical: roll `+Jr Ω̄ θ̇`, pitch `−Jr Ω̄ φ̇`; paper: the opposite).
pub(crate) fn paper_model_rhs(
    m: &NominalModel,
    gyro: GyroSign,
    x: &[f64; 12],
    u: [f64; 4],
    omega_bar: f64,
) -> [f64; 12] {
    let [phi, dphi, theta, dtheta, psi, dpsi, _, dx, _, dy, _, dz] = *x;
    let (ix, iy, iz) = (m.inertia.x, m.inertia.y, m.inertia.z);
    let g = match gyro {
        GyroSign::Physical => 1.0,
        GyroSign::Paper => -1.0,
    };
    let jr = m.rotor_inertia_jr;
    let ddphi = (dtheta * dpsi * (iy - iz) - m.kfa.x * dphi * dphi
        + g * jr * omega_bar * dtheta
        + m.arm_m * u[1])
        / ix;
    let ddtheta = (dphi * dpsi * (iz - ix) - m.kfa.y * dtheta * dtheta - g * jr * omega_bar * dphi
        + m.arm_m * u[2])
        / iy;
    let ddpsi = (dphi * dtheta * (ix - iy) - m.kfa.z * dpsi * dpsi + u[3]) / iz;
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let ddx = ((cf * st * cp + sf * sp) * u[0] - m.kft.x * dx) / m.mass_kg;
    let ddy = ((cf * st * sp - sf * cp) * u[0] - m.kft.y * dy) / m.mass_kg;
    let ddz = ((cf * ct) * u[0] - m.kft.z * dz) / m.mass_kg - m.gravity;
    [
        dphi, ddphi, dtheta, ddtheta, dpsi, ddpsi, dx, ddx, dy, ddy, dz, ddz,
    ]
}

/// A sensed state that is exactly the paper state `x` with rotor speeds `w`.
pub(crate) fn sensed_from(t: f64, x: &[f64; 12], w: &[f64]) -> SensedState {
    SensedState {
        t,
        euler: Vector3::new(x[0], x[2], x[4]),
        euler_rates: Vector3::new(x[1], x[3], x[5]),
        p_w: Vector3::new(x[6], x[8], x[10]),
        v_w: Vector3::new(x[7], x[9], x[11]),
        rotor_speeds: w.iter().copied().collect::<RotorVec>(),
    }
}
