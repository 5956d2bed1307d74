//! `closed-loop demo`: Section 4's Table 2, Section 5's analogue, Figure 2 and the plots.

use crate::shared::{identify_plant, load, max_abs, metrics_of, plots, timed_run};
use closed_loop::Result;
use closed_loop::Value;
use closed_loop::bode;
use closed_loop::metrics::{self, DEG};
use closed_loop::scenarios::{self, LAWS, PAPER_RIG};
use std::path::Path;
use std::time::Instant;

pub fn demo(dir: &Path, out: Option<&Path>, no_plots: bool) -> Result {
    let out = out
        .map(Path::to_path_buf)
        .unwrap_or_else(closed_loop::demo_dir);
    std::fs::create_dir_all(&out)?;
    let controller = load(dir, "tsmcspo")?;
    let plant = load(dir, "hydraulic_servo")?;
    let total = Instant::now();

    println!("Section 4: reduced plant (model = 1), Figure 6 reference, 0-40 s, h = 2 ms");
    let mut table = Vec::new();
    for (law, _) in LAWS {
        let cfg = scenarios::section4(law)?;
        let trace = timed_run(&controller, &plant, &cfg)?;
        trace.write_csv(&out.join(format!("section4_{law}.csv")))?;
        table.push((law, metrics_of(&trace)));
    }
    let t2 = metrics::table2(&table);
    println!("\n{t2}");
    println!(
        "The TSMC row does not reproduce: with eta2 = 0.6 above the perturbation's bound TSMC tracks \
almost exactly in SI units (see docs/loop.md)."
    );
    std::fs::write(out.join("table2.txt"), &t2)?;

    println!("\nIdentification of J1, D1 on the nonlinear plant (model = 2), PRBS +-1 V, 20 s");
    let params = vec![("model".to_string(), Value::Int(2))];
    let id = identify_plant(&plant, &params)?;
    print!("{}", id.report());
    let theta_start = scenarios::start_value(&plant, "theta_start")?;

    println!(
        "\nSection 5 analogue: nonlinear plant, encoder, |u| <= 10 V, sat switching eps_c = 0.2, Gamma = 1, \
J1 = {:.4e}, D1 = {:.4}, reference from theta_start = {:.3} deg",
        id.j1,
        id.d1,
        theta_start * DEG
    );
    let mut rig = Vec::new();
    for (law, lambda_d, paper) in PAPER_RIG {
        let cfg = scenarios::section5(law, lambda_d, id.j1, id.d1, theta_start)?;
        let trace = timed_run(&controller, &plant, &cfg)?;
        trace.write_csv(&out.join(format!("section5_{law}_ld{lambda_d}.csv")))?;
        let m = metrics_of(&trace);
        let umax = max_abs(&trace.column("u"));
        rig.push((law, lambda_d, paper, m, umax));
    }
    // Beyond the paper: TSMCSPO with direction-dependent damping, D1 of each direction from
    // identify's step experiment (docs/controller.md, eq. 34a-34c).
    let steady = id
        .steady
        .ok_or("identify did not run its step experiment (no direction split)")?;
    let mut asym = Vec::new();
    for lambda_d in [10.0, 20.0] {
        let cfg = scenarios::section5_asymmetric(
            "TSMCSPO",
            lambda_d,
            id.j1,
            steady.d1_extend,
            steady.d1_retract,
            theta_start,
        )?;
        let trace = timed_run(&controller, &plant, &cfg)?;
        trace.write_csv(&out.join(format!("section5_TSMCSPO_asymmetry_ld{lambda_d}.csv")))?;
        let m = metrics_of(&trace);
        let umax = max_abs(&trace.column("u"));
        asym.push((lambda_d, m, umax));
    }
    let mut s5 = String::from(
        "Section 5 analogue (ours on the nonlinear plant FMU | paper's rig), degrees\n",
    );
    s5.push_str(&format!(
        "{:<22}{:>6}{:>26}{:>14}{:>12}{:>10}\n",
        "law", "ld", "max error 1-25 s | rig", "t of max", "ss error", "max |u|"
    ));
    for (law, lambda_d, paper, m, umax) in &rig {
        s5.push_str(&format!(
            "{:<22}{:>6}{:>26}{:>14.2}{:>12.5}{:>10.3}\n",
            law,
            lambda_d,
            format!("{:.4} | {:.4}", m.max_error, paper),
            m.t_max_error,
            m.steady_state,
            umax
        ));
    }
    s5.push_str(&format!(
        "Beyond the paper (asymmetry = direction, D1 = {:.4} extending, D1_retract = {:.4} retracting, from identify's steps):\n",
        steady.d1_extend, steady.d1_retract
    ));
    for (lambda_d, m, umax) in &asym {
        let base = rig
            .iter()
            .find(|(law, ld, ..)| *law == "TSMCSPO" && ld == lambda_d)
            .map(|(_, _, _, m, _)| m.max_error)
            .unwrap_or(f64::NAN);
        s5.push_str(&format!(
            "{:<22}{:>6}{:>26}{:>14.2}{:>12.5}{:>10.3}\n",
            "TSMCSPO + asymmetry",
            lambda_d,
            format!(
                "{:.4} ({:+.0} % vs {:.4})",
                m.max_error,
                100.0 * (m.max_error / base - 1.0),
                base
            ),
            m.t_max_error,
            m.steady_state,
            umax
        ));
    }
    println!("\n{s5}");
    std::fs::write(out.join("section5.txt"), &s5)?;

    println!("Figure 2: Psi_hat/Psi of the controller FMU's observer vs eq. 16");
    let mut csv =
        String::from("lambda_d,omega,gain_db,phase_deg,theory_gain_db,theory_phase_deg\n");
    for lambda_d in [10.0, 20.0] {
        let start = Instant::now();
        let points = bode::sweep(&controller, lambda_d)?;
        let worst =
            points
                .iter()
                .filter(|p| p.omega <= 10.0)
                .fold((0.0_f64, 0.0_f64), |(g, ph), p| {
                    (
                        g.max((p.gain_db - p.theory_gain_db).abs()),
                        ph.max((p.phase_deg - p.theory_phase_deg).abs()),
                    )
                });
        println!(
            "  ran bode lambda_d = {lambda_d:<4} {} frequencies in {:.3} s; up to 10 rad/s within {:.3} dB and {:.2} deg of eq. 16",
            points.len(),
            start.elapsed().as_secs_f64(),
            worst.0,
            worst.1
        );
        for p in points {
            csv.push_str(&format!(
                "{lambda_d},{:e},{:e},{:e},{:e},{:e}\n",
                p.omega, p.gain_db, p.phase_deg, p.theory_gain_db, p.theory_phase_deg
            ));
        }
    }
    std::fs::write(out.join("bode.csv"), csv)?;
    std::fs::write(out.join("identified.txt"), id.report())?;

    if !no_plots {
        plots(&[out.as_os_str()])?;
    }
    println!(
        "\ndemo done in {:.1} s; CSVs and plots in {}",
        total.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}
