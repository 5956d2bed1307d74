//! The excitation experiment: the PRBS and its centering feedback on the plant alone, recorded.

use crate::Result;
use crate::cosim::transform;
use crate::import::fmu::Value;
use crate::plant::PlantModel;
use crate::plant::mapping::Mapping;

/// The excitation experiment's settings.
#[derive(Clone, Debug)]
pub struct Excitation {
    pub h: f64,
    pub duration: f64,
    /// PRBS amplitude \[V\].
    pub amplitude: f64,
    /// Mean of the PRBS and of the step levels, in V (a plant that needs a holding command).
    pub offset: f64,
    /// Proportional centering feedback [V/rad].
    pub kp: f64,
    /// PRBS hold times are 1..=max_hold steps.
    pub max_hold: usize,
    pub seed: u64,
}

impl Default for Excitation {
    fn default() -> Self {
        Excitation {
            h: 0.002,
            duration: 20.0,
            amplitude: 1.0,
            offset: 0.0,
            kp: 2.0,
            max_hold: 100,
            seed: 0x5eed_1234_abcd_0001,
        }
    }
}

/// Deterministic 64-bit generator (SplitMix64) for the PRBS.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The recorded experiment: u_k held over [t_k, t_k+1), θ_k at t_k (one more θ than u).
pub struct Record {
    pub h: f64,
    pub u: Vec<f64>,
    pub theta: Vec<f64>,
    /// The excitation's centre \[V\] (its offset): fit A± splits u about it.
    pub centre: f64,
}

/// Runs the excitation on the plant FMU (its parameters `params` set first).
pub fn excite(
    plant: &dyn PlantModel,
    params: &[(String, Value)],
    ex: &Excitation,
) -> Result<Record> {
    excite_mapped(plant, &Mapping::hydraulic_servo(false), params, ex)
}

/// The excitation through a mapping: u in the controller's unit, θ its mapped position.
pub fn excite_mapped(
    plant: &dyn PlantModel,
    mapping: &Mapping,
    params: &[(String, Value)],
    ex: &Excitation,
) -> Result<Record> {
    let mut p = plant.new_instance("identify")?;
    for (name, v) in params {
        p.set(name, *v)?;
    }
    let vr_theta = p.output(&mapping.position.name)?;
    let vr_u = p.input(&mapping.input.name)?;
    p.initialize(0.0, ex.duration)?;
    let n = (ex.duration / ex.h).round() as usize;
    let mut rng = SplitMix(ex.seed);
    let mut theta = Vec::with_capacity(n + 1);
    let mut u = Vec::with_capacity(n);
    let mut y = [0.0];
    p.get_outputs(&[vr_theta], &mut y)?;
    let theta0 = transform(&mapping.position, y[0]);
    let mut level = ex.amplitude;
    let mut hold = 0usize;
    for k in 0..n {
        let t = k as f64 * ex.h;
        p.get_outputs(&[vr_theta], &mut y)?;
        let th = transform(&mapping.position, y[0]);
        if !th.is_finite() {
            return Err(format!(
                "identification: at t = {t} s the plant's `{}` is {}",
                mapping.position.name, y[0]
            )
            .into());
        }
        theta.push(th);
        if hold == 0 {
            level = if rng.next_u64() & 1 == 0 {
                ex.amplitude
            } else {
                -ex.amplitude
            };
            hold = 1 + (rng.next_u64() % ex.max_hold as u64) as usize;
        }
        hold -= 1;
        let uk = ex.offset + level + ex.kp * (theta0 - th);
        u.push(uk);
        p.set_inputs(&[vr_u], &[transform(&mapping.input, uk)])?;
        p.do_step(t, ex.h)?;
    }
    p.get_outputs(&[vr_theta], &mut y)?;
    theta.push(transform(&mapping.position, y[0]));
    p.terminate()?;
    Ok(Record {
        h: ex.h,
        u,
        theta,
        centre: ex.offset,
    })
}
