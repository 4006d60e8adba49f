//! Case `determinism`: bitwise-identical states across thread counts and across a
//! checkpoint–restart.

use super::scenes::{TankSpec, dam_solver, state_bits};
use super::{Case, Ctx, Outcome, Table};
use crate::verify::Check;
use sph_core::{Integrator, TimeStepControl};

pub const CASE: Case = Case {
    id: "determinism",
    description: "The 2D dam break (ghost walls, δ-SPH, a/dx = 20; 40 without --quick) run in rayon pools of 1 and 2 threads must give bitwise-identical particle states and clocks, for both integrators; and a run checkpointed half-way, restored into a fresh solver and continued must give bitwise the state of the uninterrupted run.",
    run,
};

fn run_in_pool(threads: usize, res: usize, integrator: Integrator, steps: u64) -> Result<Vec<u64>, String> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?;
    pool.install(|| {
        let mut s = dam_solver(res, integrator, TimeStepControl::default())?;
        for _ in 0..steps {
            s.step(None).map_err(|e| e.to_string())?;
        }
        Ok(state_bits(&s))
    })
}

fn restart(res: usize, integrator: Integrator, steps: u64) -> Result<(bool, bool), String> {
    let mut straight = dam_solver(res, integrator, TimeStepControl::default())?;
    for _ in 0..steps {
        straight.step(None).map_err(|e| e.to_string())?;
    }
    let mut first = dam_solver(res, integrator, TimeStepControl::default())?;
    for _ in 0..steps / 2 {
        first.step(None).map_err(|e| e.to_string())?;
    }
    let cp = first.checkpoint();
    drop(first);
    let mut second = dam_solver(res, integrator, TimeStepControl::default())?;
    second.restore(&cp).map_err(|e| e.to_string())?;
    for _ in steps / 2..steps {
        second.step(None).map_err(|e| e.to_string())?;
    }
    Ok((state_bits(&second) == state_bits(&straight), second.step_count() == steps))
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let (res, steps) = if ctx.quick { (20, 300) } else { (40, 1000) };
    let mut out = Outcome::default();
    let mut t = Table::new("Bitwise comparisons", &["integrator", "1 vs 2 threads", "restart vs straight"]);
    for integrator in [Integrator::Leapfrog, Integrator::PredictorCorrector] {
        let one = run_in_pool(1, res, integrator, steps)?;
        let two = run_in_pool(2, res, integrator, steps)?;
        let threads_ok = one == two;
        let (restart_ok, count_ok) = restart(res, integrator, steps)?;
        t.row(vec![
            integrator.name().into(),
            if threads_ok { "identical".into() } else { "DIFFER".into() },
            if restart_ok && count_ok { "identical".into() } else { "DIFFER".into() },
        ]);
        out.checks.push(Check::at_most(
            format!("{}: 1 vs 2 threads differ (0 = bitwise identical)", integrator.name()),
            if threads_ok { 0.0 } else { 1.0 },
            0.0,
        ));
        out.checks.push(Check::at_most(
            format!("{}: restart differs (0 = bitwise identical)", integrator.name()),
            if restart_ok && count_ok { 0.0 } else { 1.0 },
            0.0,
        ));
    }
    out.tables.push(t);
    let _ = TankSpec::hydrostatic;
    out.notes.push(format!(
        "{steps} steps of the dam break at a/dx = {res}; the state compared is every fluid field (x, v, m, ρ, p, u, h, ids in order) and the clock. The checkpoint is taken at step {}, across a resort boundary.",
        steps / 2
    ));
    Ok(out)
}
