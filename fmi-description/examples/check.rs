//! `cargo run -p fmi-description --example check -- FILE...`: reads each modelDescription.xml
//! (or the one inside each .fmu) as the native master does, and prints whether it is taken, the
//! line and the reason if not, and what it carries that the master does not use.

use fmi_description::ModelDescription;
use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut refused = 0;
    for file in std::env::args().skip(1) {
        let path = Path::new(&file);
        let read = if path.extension().is_some_and(|e| e == "fmu") {
            ModelDescription::from_fmu(path)
        } else {
            std::fs::read_to_string(path)
                .map_err(|e| format!("{file}: {e}").into())
                .and_then(|xml| ModelDescription::parse(&xml).map_err(Into::into))
        };
        match read {
            Ok(d) => {
                let interfaces: Vec<&str> = [
                    ("ModelExchange", &d.model_exchange),
                    ("CoSimulation", &d.co_simulation),
                    ("ScheduledExecution", &d.scheduled_execution),
                ]
                .into_iter()
                .filter(|(_, i)| i.is_some())
                .map(|(name, _)| name)
                .collect();
                println!(
                    "taken   {file}: FMI {} {}, {} variables, {}",
                    d.fmi_version,
                    d.model_name,
                    d.variables.len(),
                    interfaces.join(" + ")
                );
                for line in &d.unused {
                    println!("        not used: {line}");
                }
            }
            Err(e) => {
                refused += 1;
                println!("REFUSED {file}: {e}");
            }
        }
    }
    if refused == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
