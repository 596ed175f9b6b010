//! A scenario's sweep expanded into runs (every combination of each family's axes), run
//! in parallel with rayon, telling a caller's [`Progress`] callback after each run.

use std::sync::atomic::{AtomicUsize, Ordering};

use exodyn_codegen::description::{Balance, Scenario, Sweep};
use rayon::prelude::*;

use crate::balance::{self, BalancePlant, Run, RunSpec, Support};

/// `v` with at most three significant decimals, for labels.
fn short(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The runs of a balance scenario, in a fixed order: families in file order, then the
/// axes direction, plant, authority, saturation, variant.
pub fn specs(balance: &Balance) -> Vec<RunSpec> {
    let mut out = Vec::new();
    for (family, sweep) in &balance.sweep {
        out.extend(family_specs(balance, family, sweep));
    }
    out
}

fn family_specs(balance: &Balance, family: &str, sweep: &Sweep) -> Vec<RunSpec> {
    let directions: Vec<Option<exodyn_codegen::description::Direction>> =
        if sweep.direction.is_empty() {
            vec![balance.push.as_ref().map(|p| p.direction)]
        } else {
            sweep.direction.iter().copied().map(Some).collect()
        };
    let plants: Vec<[f64; 3]> = if sweep.plant.is_empty() {
        vec![balance.plant]
    } else {
        sweep.plant.clone()
    };
    let authorities: Vec<Option<f64>> = if sweep.authority.is_empty() {
        vec![None]
    } else {
        sweep.authority.iter().copied().map(Some).collect()
    };
    let limits: Vec<Option<f64>> = if sweep.saturation.is_empty() {
        vec![balance.saturation.map(|s| s.limit)]
    } else {
        sweep.saturation.iter().copied().map(Some).collect()
    };
    let variants: Vec<(bool, bool)> = if sweep.saturation_variant.is_empty() {
        vec![balance
            .saturation
            .map_or((true, true), |s| (s.total, s.per_leg))]
    } else {
        sweep.saturation_variant.clone()
    };
    let mut out = Vec::new();
    for &direction in &directions {
        for &plant in &plants {
            for &authority in &authorities {
                for &limit in &limits {
                    for &(total, per_leg) in &variants {
                        let mut axes = Vec::new();
                        if let Some(d) = direction {
                            axes.push(("direction".to_string(), d.as_str().to_string()));
                        }
                        if !sweep.plant.is_empty() {
                            axes.push((
                                "plant".into(),
                                format!(
                                    "m{} I{} c{}",
                                    short(plant[0]),
                                    short(plant[1]),
                                    short(plant[2])
                                ),
                            ));
                        }
                        if let Some(a) = authority {
                            axes.push(("authority".into(), short(a)));
                        }
                        if let Some(l) = limit {
                            if !sweep.saturation.is_empty() {
                                axes.push(("saturation".into(), short(l)));
                            }
                        }
                        if !sweep.saturation_variant.is_empty() {
                            let v = format!(
                                "{}_per_{}",
                                if total { "total" } else { "feedback" },
                                if per_leg { "leg" } else { "joint" }
                            );
                            axes.push(("variant".into(), v));
                        }
                        let mut label = family.to_string();
                        for (_, v) in &axes {
                            label.push('_');
                            label.push_str(&v.replace(' ', "_"));
                        }
                        let push = balance.push.clone().map(|mut p| {
                            if let Some(d) = direction {
                                p.direction = d;
                            }
                            p
                        });
                        out.push(RunSpec {
                            label,
                            family: family.to_string(),
                            axes,
                            alpha: match authority {
                                Some(a) => vec![a; balance.alpha.len()],
                                None => balance.alpha.clone(),
                            },
                            saturation: limit.map(|l| (l, total, per_leg)),
                            push,
                            plant,
                        });
                    }
                }
            }
        }
    }
    out
}

/// Told of a sweep's progress after each run finishes, from the thread that ran it: the
/// runs done so far and the total. The library never draws; the command line does.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// Runs every spec on plant `P`, in parallel, in spec order, telling `progress` (if any)
/// after each run.
pub fn run_all<P: BalancePlant<N>, const N: usize>(
    nominal: &P,
    scenario: &Scenario,
    balance: &Balance,
    specs: &[RunSpec],
    support: Support,
    progress: Option<Progress>,
) -> Vec<Run> {
    let done = AtomicUsize::new(0);
    let total = specs.len();
    specs
        .par_iter()
        .map(|spec| {
            let run = balance::run::<P, N>(nominal, scenario, balance, spec, support);
            let k = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(tell) = progress {
                tell(k, total);
            }
            run
        })
        .collect()
}
