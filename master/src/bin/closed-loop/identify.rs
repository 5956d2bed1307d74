//! `closed-loop identify`: J1, D1 (and D1_retract, the dead band) of any plant FMU through a
//! mapping, and the controller's recommended parameters.

use crate::plant::Plant;
use crate::{ExcitationArgs, PlantArgs};
use closed_loop::Result;
use closed_loop::ident::{self, Excitation, Recommendation};
use closed_loop::mapping;
use std::path::Path;

pub fn identify_cmd(plant: &PlantArgs, excitation: &ExcitationArgs, out: Option<&Path>) -> Result {
    let p = plant.resolve()?;
    let ex = excitation.excitation()?;
    let rec = identify_through(&p, &ex)?;
    // The summary lines scripts read (fmu-test/loop_helpers.py), as before the mapping.
    println!(
        "controller parameters: J1 = {:.6e}, D1 = {:.6}",
        rec.j1, rec.d1
    );
    if let Some(st) = &rec.id.steady {
        println!(
            "  with asymmetry = 1 (direction): D1 = {:.6}, D1_retract = {:.6}",
            st.d1_extend, st.d1_retract
        );
    }
    if let Some(dir) = out {
        std::fs::create_dir_all(dir)?;
        std::fs::write(dir.join("identified.txt"), rec.report())?;
        mapping::write_ssv(&dir.join("controller.ssv"), "identified", &rec.parameters())?;
        println!(
            "wrote {} and {}",
            dir.join("identified.txt").display(),
            dir.join("controller.ssv").display()
        );
    }
    match &rec.refusal {
        Some(r) => Err(format!("identification refused: {r}").into()),
        None => Ok(()),
    }
}

/// Identification as `identify` prints it.
pub fn identify_through(p: &Plant, ex: &Excitation) -> Result<Recommendation> {
    let m = &p.mapping;
    println!(
        "identify {}: input `{}` = {} * u + {}, position theta = {} * `{}`; velocity: {}",
        p.model.path().display(),
        m.input.name,
        m.input.gain,
        m.input.offset,
        m.position.gain,
        m.position.name,
        m.velocity_source()
    );
    println!(
        "  PRBS {} +- {} V with random holds of 1-100 steps, centering feedback {} V/rad, {} s at {} ms; then steps of +-1, +-2 x {} V around {} V",
        ex.offset,
        ex.amplitude,
        ex.kp,
        ex.duration,
        p.h * 1e3,
        ex.amplitude,
        ex.offset
    );
    let ex = &Excitation {
        h: p.h,
        ..ex.clone()
    };
    let u_max = m.u_max(&p.vars).map(|u| (u, p.input_range.clone()));
    let rec = ident::identify_mapped(p.model.as_ref(), m, &p.params, ex, u_max)?;
    print!("{}", rec.report());
    Ok(rec)
}
