//! do_step does not allocate on the success path: a counting global allocator around it (this
//! thread's allocations only).
#![allow(clippy::unwrap_used)]

use fmi_core::{Model, NoLog};
use hydraulic_servo::HydraulicServo;

use fmi_test_support::alloc::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn do_step_does_not_allocate() {
    for model in [1, 2] {
        let mut m = HydraulicServo::new();
        m.values_mut().model = model;
        m.values_mut().tau_v = 0.002;
        m.update_initial_values(0.0);
        m.exit_initialization(0.0, &mut NoLog).unwrap();
        let (allocations, ()) = count_allocations(|| {
            for k in 0..2000 {
                let t = k as f64 * 0.002;
                m.values_mut().u = if k % 10 < 5 { 10.0 } else { -10.0 };
                m.values_mut().F_ext = if k % 700 < 350 { 0.0 } else { 3e4 };
                m.do_step(t, 0.002, &mut NoLog).unwrap();
            }
        });
        assert_eq!(allocations, 0, "model {model}: do_step allocated");
    }
}
