//! Kinematics benches: FK of all frames + tip Jacobian, all sphere centres with their
//! Jacobians.
fn main() {}
