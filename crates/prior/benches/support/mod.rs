//! Helpers of the benches.

pub mod cpu_time;
