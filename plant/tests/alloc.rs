//! do_step does not allocate on the success path: a counting global allocator around it.
#![allow(clippy::unwrap_used)]

use fmi2::{Model, NoLog};
use hydraulic_servo::HydraulicServo;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn do_step_does_not_allocate() {
    for model in [1, 2] {
        let mut m = HydraulicServo::new();
        m.values_mut().model = model;
        m.values_mut().tau_v = 0.002;
        m.update_initial_values(0.0);
        m.exit_initialization(0.0, &mut NoLog).unwrap();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for k in 0..2000 {
            let t = k as f64 * 0.002;
            m.values_mut().u = if k % 10 < 5 { 10.0 } else { -10.0 };
            m.values_mut().F_ext = if k % 700 < 350 { 0.0 } else { 3e4 };
            m.do_step(t, 0.002, &mut NoLog).unwrap();
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(after, before, "model {model}: do_step allocated");
    }
}
