//! do_step does not allocate on the success path: a counting global allocator around it (this
//! thread's allocations only), with every feature of the card on.
#![allow(clippy::unwrap_used)]

use fmi_core::{Model, NoLog};
use valve_amplifier::ValveAmplifier;

use fmi_test_support::alloc::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn do_step_does_not_allocate() {
    let mut m = ValveAmplifier::new();
    let v = m.values_mut();
    v.u_threshold = 0.1;
    v.i_jump = 0.05;
    v.slew_rate = 20.0;
    v.dither_amplitude = 0.02;
    m.update_initial_values(0.0);
    m.exit_initialization(0.0, &mut NoLog).unwrap();
    let (allocations, ()) = count_allocations(|| {
        for k in 0..5000 {
            m.values_mut().u = if k % 400 < 200 { 12.0 } else { -3.0 };
            m.do_step(k as f64 * 0.002, 0.002, &mut NoLog).unwrap();
        }
    });
    assert_eq!(allocations, 0, "do_step allocated");
}
