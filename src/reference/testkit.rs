//! Test-only checks shared by the trajectories.

use super::Trajectory;

/// Asserts that the analytic first and second derivatives agree with central differences of
/// the analytic value and first derivative, at each time in `times`.
///
/// With h = 1e-4 s the truncation error is h²·|f'''|/6 ≈ 2e-9·|f'''|, and the rounding error
/// ≈ 1e-16·|f|/h ≈ 1e-12·|f|: for the test trajectories (|f'''| ≲ 100) below 1e-6.
pub(crate) fn assert_derivatives_match_differences(traj: &dyn Trajectory, times: &[f64]) {
    let h = 1e-4;
    for &t in times {
        let (r, before, after) = (traj.at(t), traj.at(t - h), traj.at(t + h));
        let v = (after.p_w - before.p_w) / (2.0 * h);
        let a = (after.v_w - before.v_w) / (2.0 * h);
        let yaw_rate = (after.yaw - before.yaw) / (2.0 * h);
        let yaw_accel = (after.yaw_rate - before.yaw_rate) / (2.0 * h);
        let tol = 1e-6;
        assert!((v - r.v_w).norm() < tol, "t={t}: v {v:?} vs {:?}", r.v_w);
        assert!((a - r.a_w).norm() < tol, "t={t}: a {a:?} vs {:?}", r.a_w);
        assert!((yaw_rate - r.yaw_rate).abs() < tol, "t={t}: ψ̇");
        assert!((yaw_accel - r.yaw_accel).abs() < tol, "t={t}: ψ̈");
    }
}
