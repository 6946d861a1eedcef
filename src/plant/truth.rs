//! The simulator's truth. Only the plant, the sensors and telemetry see it; the controller
//! never does (see `types`).

use nalgebra::{UnitQuaternion, Vector3};

/// The rigid body's true state at time `t`.
#[derive(Clone, Debug, PartialEq)]
pub struct TruthState {
    /// Simulation time, s.
    pub t: f64,
    /// Centre-of-mass position, world (ENU), m.
    pub p_w: Vector3<f64>,
    /// Centre-of-mass velocity, world, m/s.
    pub v_w: Vector3<f64>,
    /// Attitude: rotation body (FLU) → world.
    pub q_wb: UnitQuaternion<f64>,
    /// Angular velocity in the body frame, rad/s.
    pub omega_b: Vector3<f64>,
    /// Touching the ground.
    pub in_contact: bool,
}

impl TruthState {
    /// ZYX Euler angles `[φ, θ, ψ]` with `R = Rz(ψ)·Ry(θ)·Rx(φ)` (the paper's (4)), rad.
    pub fn euler(&self) -> Vector3<f64> {
        let (roll, pitch, yaw) = self.q_wb.euler_angles();
        Vector3::new(roll, pitch, yaw)
    }

    /// Euler-angle rates `[φ̇, θ̇, ψ̇]` from the body rates by the exact kinematic relation (3).
    pub fn euler_rates(&self) -> Vector3<f64> {
        euler_rates_from_body_rates(&self.euler(), &self.omega_b)
    }

    /// Angular velocity in the world frame, rad/s.
    pub fn omega_w(&self) -> Vector3<f64> {
        self.q_wb * self.omega_b
    }

    /// Every number is finite.
    pub fn is_finite(&self) -> bool {
        self.p_w
            .iter()
            .chain(self.v_w.iter())
            .chain(self.omega_b.iter())
            .all(|v| v.is_finite())
            && self.q_wb.coords.iter().all(|v| v.is_finite())
    }
}

/// `[φ̇, θ̇, ψ̇]` from body rates `[p, q, r]` for ZYX angles: singular at θ = ±90° (the rates are
/// then reported as non-finite rather than silently wrong).
pub fn euler_rates_from_body_rates(euler: &Vector3<f64>, omega_b: &Vector3<f64>) -> Vector3<f64> {
    let (sphi, cphi) = euler.x.sin_cos();
    let (sth, cth) = euler.y.sin_cos();
    let (p, q, r) = (omega_b.x, omega_b.y, omega_b.z);
    Vector3::new(
        p + (sphi * q + cphi * r) * sth / cth,
        cphi * q - sphi * r,
        (sphi * q + cphi * r) / cth,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrating the Euler rates must reproduce the attitude that integrating the body rates
    /// gives: a check of (3) against quaternion kinematics.
    #[test]
    fn euler_rates_integrate_to_the_quaternion_attitude() {
        let omega_b = Vector3::new(0.3, -0.2, 0.5);
        let dt = 1e-5;
        let mut q = UnitQuaternion::from_euler_angles(0.1, 0.2, -0.3);
        let mut e = Vector3::new(0.1, 0.2, -0.3);
        for _ in 0..100_000 {
            let rates = euler_rates_from_body_rates(&e, &omega_b);
            e += rates * dt;
            q *= UnitQuaternion::from_scaled_axis(omega_b * dt);
        }
        let (r, p, y) = q.euler_angles();
        assert!(
            (Vector3::new(r, p, y) - e).norm() < 1e-4,
            "{e:?} vs {:?}",
            (r, p, y)
        );
    }
}
