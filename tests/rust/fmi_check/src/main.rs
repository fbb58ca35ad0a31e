//! The example of docs/tools.md with the Rust `fmi` crate: ContinuumArm.fmu (first argument)
//! in air with 5 N on actuator 1, steps of 1 ms to 1 s; prints l[1] at 1 s and the number of
//! solver steps (a `local` Integer), in the format the Python examples print.
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::import;
use fmi::traits::FmiImport;

fn main() {
    let path = std::env::args().nth(1).expect("usage: fmi_check ContinuumArm.fmu");
    let fmu: Fmi2Import = import::from_path(&path).expect("load the FMU");
    let md = fmu.model_description();
    let vr = |name: &str| md.model_variable_by_name(name).expect(name).value_reference;
    let (tau1, l1, water, steps) = (vr("tau_e[1]"), vr("l[1]"), vr("in_water"), vr("n_steps"));
    let mut cs = fmu.instantiate_cs("arm", false, false).expect("instantiate");
    cs.setup_experiment(None, 0.0, Some(1.0)).expect("setup");
    cs.set_real(&[tau1], &[5.0]).expect("set tau_e[1]");
    cs.set_boolean(&[water], &[0]).expect("set in_water");
    cs.enter_initialization_mode().expect("enter init");
    cs.exit_initialization_mode().expect("exit init");
    for k in 0..1000 {
        cs.do_step(k as f64 * 1e-3, 1e-3, true).expect("doStep");
    }
    let mut l = [0.0];
    let mut n = [0];
    cs.get_real(&[l1], &mut l).expect("get l[1]");
    cs.get_integer(&[steps], &mut n).expect("get n_steps");
    println!("l[1](1 s) = {:?}", l[0]);
    println!("n_steps = {}", n[0]);
}
