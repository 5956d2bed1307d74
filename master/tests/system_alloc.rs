//! A step of a system plant allocates nothing in the master: the wrapped plant
//! (fmu-test/systems/wrapped_servo, nested, a transformation at each level) and a chain with a
//! stimulus replaced, stepped through the loop's `PlantInstance` seam.
//!
//! The plant FMU is the packed one (`cargo xtask fmu`; `cargo xtask test` packs first). Its own
//! allocator is its library's, not counted here: tests/no_alloc.rs checks the FMU.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use closed_loop::plant::{PlantModel, SystemPlant, Wiring};
use closed_loop::system::Ports;
use fmi_test_support::alloc::{CountingAllocator, count_allocations};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn a_step_of_a_system_plant_allocates_nothing() {
    let fmu = closed_loop::fmu_dir().join("hydraulic_servo.fmu");
    assert!(fmu.exists(), "{} (run `cargo xtask fmu`)", fmu.display());
    let dir = closed_loop::target_dir().join("system-plant").join("alloc");
    std::fs::create_dir_all(dir.join("resources")).unwrap();
    let wrapped = closed_loop::workspace_root().join("fmu-test/systems/wrapped_servo");
    for name in ["SystemStructure.ssd", "servo.ssv"] {
        std::fs::copy(wrapped.join(name), dir.join(name)).unwrap();
    }
    std::fs::copy(&fmu, dir.join("resources/hydraulic_servo.fmu")).unwrap();
    // The command driven into the component's own input inside: a connection replaced.
    let wiring = Wiring {
        ports: Ports {
            drive: vec!["servo.hydraulic.u".into()],
            read: vec!["servo.hydraulic.theta_meas".into()],
            insert: Vec::new(),
        },
        ..Wiring::default()
    };
    for wiring in [Wiring::default(), wiring] {
        let plant = SystemPlant::load(&dir, &wiring).unwrap();
        let mut p = plant.new_instance("alloc").unwrap();
        let input = if wiring.ports.drive.is_empty() {
            "command"
        } else {
            "servo.hydraulic.u"
        };
        let u = p.input(input).unwrap();
        let out = [p.output("angle").unwrap(), p.output("rate").unwrap()];
        p.initialize(0.0, 1.0).unwrap();
        let mut y = [0.0; 2];
        let (allocations, moved) = count_allocations(|| {
            let mut moved = 0.0_f64;
            for k in 0..200 {
                p.set_inputs(&[u], &[2.0]).unwrap();
                p.do_step(k as f64 * 0.002, 0.002).unwrap();
                p.get_outputs(&out, &mut y).unwrap();
                moved = moved.max(y[0].abs());
            }
            moved
        });
        assert_eq!(allocations, 0, "{input}: the master allocated in a step");
        assert!(
            moved > 1e-4,
            "{input}: the plant did not move ({moved} rad)"
        );
        p.terminate().unwrap();
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
