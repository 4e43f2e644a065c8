//! Fixed-step co-simulation: integer time, multi-rate by integer step
//! ratios, Jacobi (default) or Gauss–Seidel, initialization through the FMI
//! initialization mode, timed events, observers.
//!
//! Call order per base tick m (time t_m = start + m·base, computed from the
//! integer tick, never accumulated):
//! 1. slaves whose step ended at t_m publish their outputs;
//! 2. observers sample (every `interval` ticks);
//! 3. events at t_m are applied;
//! 4. Jacobi: every slave due at m gets its inputs from the published
//!    outputs, then all due slaves step t_m → t_m + ratio·base.
//!    Gauss–Seidel: in the stated order, each due slave gets its inputs,
//!    steps, and publishes at once, so later slaves see its new outputs.

use crate::fmi::CallError;
use crate::slave::{Slave, Value, VarInfo};

/// A connection from an output to an input.
#[derive(Clone, Debug)]
pub struct Connection {
    /// Source slave index.
    pub from: usize,
    /// Source variable.
    pub from_var: VarInfo,
    /// Target slave index.
    pub to: usize,
    /// Target variable.
    pub to_var: VarInfo,
    /// Unit conversion `to = a·from + b` for Real connections between
    /// different but compatible units (kt → m/s); `None`: value as is.
    pub convert: Option<(f64, f64)>,
}

impl Connection {
    /// Whether this connection sets variable `var` of slave `slave`.
    pub fn feeds(&self, slave: usize, var: &VarInfo) -> bool {
        self.to == slave && self.to_var.vr == var.vr && self.to_var.ty == var.ty
    }
}

/// A timed event: set a variable at a tick.
#[derive(Clone, Debug)]
pub struct Event {
    /// Base tick at which it applies.
    pub tick: u64,
    /// Slave index.
    pub slave: usize,
    /// Variable.
    pub var: VarInfo,
    /// Value (SI).
    pub value: Value,
}

/// Coupling method.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Method {
    /// All step, then exchange (libcosim's fixed-step algorithm).
    Jacobi,
    /// Step one after another in this order of slave indices.
    GaussSeidel(Vec<usize>),
}

/// The system: slaves, connections, start values.
pub struct System {
    /// Slaves.
    pub slaves: Vec<Box<dyn Slave>>,
    /// Connections.
    pub connections: Vec<Connection>,
    /// Start values set before initialization.
    pub start_values: Vec<(usize, VarInfo, Value)>,
    /// Per slave: whether its outputs are at the current sampling time
    /// (its last step ended now). A slave in the middle of a longer step
    /// already holds the values of its step's end; observers keep its
    /// earlier values instead. Set by the algorithm before each sample.
    pub fresh: Vec<bool>,
}

/// The stepping parameters.
#[derive(Clone, Debug)]
pub struct Stepping {
    /// Start time, s.
    pub start: f64,
    /// Base step in nanoseconds (as libcosim).
    pub base_ns: u64,
    /// Number of base ticks to run.
    pub ticks: u64,
    /// Step of each slave as a multiple of the base step.
    pub ratios: Vec<u64>,
    /// Coupling method.
    pub method: Method,
}

impl Stepping {
    /// Time of a tick: start + m·base, from integers.
    pub fn time(&self, m: u64) -> f64 {
        self.start + (m as u128 * self.base_ns as u128) as f64 / 1e9
    }
    /// Stop time.
    pub fn stop(&self) -> f64 {
        self.time(self.ticks)
    }
    /// Base step, s.
    pub fn base(&self) -> f64 {
        self.base_ns as f64 / 1e9
    }
}

/// What the system looks like to an observer at a sampling point.
pub trait Observer {
    /// Called at each sampling tick (tick 0 after initialization, and the last tick).
    fn sample(&mut self, tick: u64, t: f64, sys: &mut System) -> Result<(), String>;
    /// Called once when the run ends, also after an error.
    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }
}

/// Something that sets inputs before each step (input tables).
pub trait InputSource {
    /// Set inputs for the step that starts at tick `m`, time `t`
    /// (also called once in initialization mode with m = 0).
    fn apply(&mut self, m: u64, t: f64, sys: &mut System) -> Result<(), CallError>;
}

/// How a run that did not fail ended.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Set when an FMU ended the simulation before the stop time
    /// (fmi2Discard with fmi2Terminated true, as the FMI standard allows):
    /// results up to `time` are complete.
    pub ended: Option<Ended>,
}

/// An FMU ended the simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Ended {
    /// Instance name.
    pub instance: String,
    /// Time of the last complete step of the system.
    pub time: f64,
    /// What the FMU logged with it.
    pub message: String,
}

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// An FMU call failed.
    #[error("{0}")]
    Call(#[from] CallError),
    /// An observer failed (e.g. the disk is full).
    #[error("recording failed: {0}")]
    Observer(String),
}

struct Cache {
    /// Per connection, the latest published value.
    values: Vec<Value>,
}

fn publish(sys: &mut System, cache: &mut Cache, slave: usize) -> Result<(), CallError> {
    for (k, c) in sys.connections.iter().enumerate() {
        if c.from == slave {
            let v = sys.slaves[slave].get_value(&c.from_var)?;
            cache.values[k] = match (c.convert, v) {
                (Some((a, b)), Value::Real(x)) => Value::Real(a * x + b),
                (_, v) => v,
            };
        }
    }
    Ok(())
}

fn feed(sys: &mut System, cache: &Cache, slave: usize) -> Result<(), CallError> {
    for (k, c) in sys.connections.iter().enumerate() {
        if c.to == slave {
            sys.slaves[slave].set_value(&c.to_var, &cache.values[k])?;
        }
    }
    Ok(())
}

/// Run a system. Observers are finished in every case, so all results up
/// to the last good step are on disk when an error is returned.
pub fn run(
    sys: &mut System,
    st: &Stepping,
    events: &[Event],
    observers: &mut [&mut dyn Observer],
    interval: u64,
) -> Result<Outcome, RunError> {
    run_with(sys, st, events, &mut [], observers, interval)
}

/// [`run`] with input sources applied before each step.
pub fn run_with(
    sys: &mut System,
    st: &Stepping,
    events: &[Event],
    inputs: &mut [&mut dyn InputSource],
    observers: &mut [&mut dyn Observer],
    interval: u64,
) -> Result<Outcome, RunError> {
    let r = run_inner(sys, st, events, inputs, observers, interval.max(1));
    let mut fin = Ok(());
    for o in observers.iter_mut() {
        if let Err(e) = o.finish() {
            fin = Err(RunError::Observer(e));
        }
    }
    r.and_then(|o| fin.map(|()| o))
}

fn run_inner(
    sys: &mut System,
    st: &Stepping,
    events: &[Event],
    inputs: &mut [&mut dyn InputSource],
    observers: &mut [&mut dyn Observer],
    interval: u64,
) -> Result<Outcome, RunError> {
    let n = sys.slaves.len();
    let mut outcome = Outcome::default();
    let stop = st.stop();
    for s in sys.slaves.iter_mut() {
        s.setup(st.start, Some(stop))?;
    }
    for (i, v, x) in sys.start_values.clone() {
        sys.slaves[i].set_value(&v, &x)?;
    }
    for s in sys.slaves.iter_mut() {
        s.enter_init()?;
    }
    for inp in inputs.iter_mut() {
        inp.apply(0, st.start, sys)?;
    }
    // Initial exchange: outputs to inputs, repeated so that chains settle.
    let mut cache = Cache {
        values: vec![Value::Real(0.0); sys.connections.len()],
    };
    for _ in 0..n.max(1) {
        for i in 0..n {
            publish(sys, &mut cache, i)?;
        }
        for i in 0..n {
            feed(sys, &cache, i)?;
        }
    }
    for s in sys.slaves.iter_mut() {
        s.exit_init()?;
    }
    for i in 0..n {
        publish(sys, &mut cache, i)?;
    }
    let mut ev = events.to_vec();
    ev.sort_by_key(|e| e.tick);
    let mut next_event = 0;
    let order: Vec<usize> = match &st.method {
        Method::Jacobi => (0..n).collect(),
        Method::GaussSeidel(o) => o.clone(),
    };
    for m in 0..=st.ticks {
        let t = st.time(m);
        if m > 0 && matches!(st.method, Method::Jacobi) {
            for i in 0..n {
                if m % st.ratios[i] == 0 {
                    publish(sys, &mut cache, i)?;
                }
            }
        }
        if m % interval == 0 || m == st.ticks {
            sys.fresh = (0..n).map(|i| m % st.ratios[i] == 0).collect();
            for o in observers.iter_mut() {
                o.sample(m, t, sys).map_err(RunError::Observer)?;
            }
        }
        if m == st.ticks {
            break;
        }
        for inp in inputs.iter_mut() {
            inp.apply(m, t, sys)?;
        }
        while next_event < ev.len() && ev[next_event].tick <= m {
            let e = &ev[next_event];
            sys.slaves[e.slave].set_value(&e.var, &e.value)?;
            next_event += 1;
        }
        match &st.method {
            Method::Jacobi => {
                for &i in &order {
                    if m % st.ratios[i] == 0 {
                        feed(sys, &cache, i)?;
                    }
                }
                for &i in &order {
                    if m % st.ratios[i] == 0 {
                        let h = st.time(m + st.ratios[i]) - t;
                        step(sys, i, t, h, &mut outcome)?;
                    }
                }
            }
            Method::GaussSeidel(_) => {
                for &i in &order {
                    if m % st.ratios[i] == 0 {
                        feed(sys, &cache, i)?;
                        let h = st.time(m + st.ratios[i]) - t;
                        step(sys, i, t, h, &mut outcome)?;
                        if outcome.ended.is_some() {
                            break;
                        }
                        publish(sys, &mut cache, i)?;
                    }
                }
            }
        }
        if outcome.ended.is_some() {
            // Everything up to t_m was sampled; the system ends there.
            break;
        }
    }
    for s in sys.slaves.iter_mut() {
        s.terminate()?;
    }
    Ok(outcome)
}

/// Step one slave; a discard with fmi2Terminated is the FMU ending the
/// simulation, recorded in `outcome`, not an error.
fn step(sys: &mut System, i: usize, t: f64, h: f64, outcome: &mut Outcome) -> Result<(), RunError> {
    match sys.slaves[i].do_step(t, h) {
        Ok(()) => Ok(()),
        Err(e) if e.code == 2 && sys.slaves[i].terminated() => {
            if outcome.ended.is_none() {
                outcome.ended = Some(Ended {
                    instance: sys.slaves[i].name().to_string(),
                    time: t,
                    message: e.messages.join(" | "),
                });
            }
            Ok(())
        }
        Err(e) => Err(e.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slave::MockSlave;

    struct Rec(Vec<(u64, f64, Vec<f64>)>);
    impl Observer for Rec {
        fn sample(&mut self, tick: u64, t: f64, sys: &mut System) -> Result<(), String> {
            let mut v = Vec::new();
            for s in sys.slaves.iter_mut() {
                let mut x = [0.0; 2];
                s.get_real(&[1, 2], &mut x).map_err(|e| e.to_string())?;
                v.extend_from_slice(&x);
            }
            self.0.push((tick, t, v));
            Ok(())
        }
    }

    fn stepping(start: f64, ticks: u64, ratios: Vec<u64>, method: Method) -> Stepping {
        Stepping {
            start,
            base_ns: 100_000_000,
            ticks,
            ratios,
            method,
        }
    }

    fn chain() -> System {
        let a = MockSlave::new("a", 2.0);
        let b = MockSlave::new("b", 3.0);
        let vi = |s: &MockSlave, i: usize| s.variables()[i].clone();
        let c = Connection {
            from: 0,
            from_var: vi(&a, 1),
            to: 1,
            to_var: vi(&b, 0),
            convert: None,
        };
        let mut sys = System {
            slaves: vec![Box::new(a), Box::new(b)],
            connections: vec![c],
            start_values: vec![],
            fresh: vec![],
        };
        let u = sys.slaves[0].variables()[0].clone();
        sys.start_values.push((0, u, Value::Real(1.0)));
        sys
    }

    #[test]
    fn integer_time_ends_exactly_on_the_stop_time() {
        let st = stepping(0.0, 864_000, vec![1], Method::Jacobi);
        assert_eq!(st.stop(), 86_400.0);
        assert_eq!(st.time(3), 0.3);
        let mut acc = 0.0f64;
        for _ in 0..864_000 {
            acc += 0.1;
        }
        assert_ne!(
            acc, 86_400.0,
            "accumulation would drift; integer time does not"
        );
    }

    #[test]
    fn jacobi_delays_by_one_step_and_gauss_seidel_does_not() {
        // a: y = 2u with u = 1 → y_a = 2 after init; b: y = 3·u_b, u_b = y_a.
        for (method, want_b) in [
            (Method::Jacobi, 6.0),
            (Method::GaussSeidel(vec![0, 1]), 6.0),
        ] {
            let mut sys = chain();
            let st = Stepping {
                start: 0.0,
                base_ns: 100_000_000,
                ticks: 3,
                ratios: vec![1, 1],
                method,
            };
            let mut rec = Rec(vec![]);
            run(&mut sys, &st, &[], &mut [&mut rec], 1).unwrap();
            assert_eq!(rec.0.len(), 4);
            assert_eq!(rec.0[3].2[2], want_b);
            assert_eq!(rec.0[3].1, 0.3);
        }
        // With a changing source, Jacobi sees the value one step late.
        let mut sys = chain();
        let u = sys.slaves[0].variables()[0].clone();
        let st = stepping(0.0, 4, vec![1, 1], Method::Jacobi);
        let ev = [Event {
            tick: 1,
            slave: 0,
            var: u.clone(),
            value: Value::Real(10.0),
        }];
        let mut rec = Rec(vec![]);
        run(&mut sys, &st, &ev, &mut [&mut rec], 1).unwrap();
        // tick 1: a steps with u = 10 → y_a = 20 at tick 2; b steps at tick 2 with 20 → 60 at tick 3.
        let yb: Vec<f64> = rec.0.iter().map(|r| r.2[2]).collect();
        assert_eq!(yb, vec![6.0, 6.0, 6.0, 60.0, 60.0]);
        let mut sys = chain();
        let st = stepping(0.0, 4, vec![1, 1], Method::GaussSeidel(vec![0, 1]));
        let mut rec = Rec(vec![]);
        run(&mut sys, &st, &ev, &mut [&mut rec], 1).unwrap();
        let yb: Vec<f64> = rec.0.iter().map(|r| r.2[2]).collect();
        assert_eq!(yb, vec![6.0, 6.0, 60.0, 60.0, 60.0]);
    }

    #[test]
    fn multi_rate_steps_slow_slaves_at_their_ratio() {
        let mut sys = chain();
        let st = stepping(1.0, 10, vec![1, 5], Method::Jacobi);
        let mut rec = Rec(vec![]);
        run(&mut sys, &st, &[], &mut [&mut rec], 5).unwrap();
        // b stepped twice (ticks 0 and 5) with h = 0.5, a ten times.
        let last = &rec.0.last().unwrap().2;
        assert_eq!(last[1], 10.0);
        assert_eq!(last[3], 2.0);
        assert_eq!(
            rec.0.iter().map(|r| r.0).collect::<Vec<_>>(),
            vec![0, 5, 10]
        );
        assert_eq!(rec.0[2].1, 2.0);
    }

    #[test]
    fn an_error_mid_run_stops_with_instance_call_and_time_and_keeps_the_samples() {
        let mut sys = chain();
        let mut b = MockSlave::new("b", 3.0);
        b.fail_at = Some(2);
        sys.slaves[1] = Box::new(b);
        let st = stepping(0.0, 10, vec![1, 1], Method::Jacobi);
        let mut rec = Rec(vec![]);
        let e = run(&mut sys, &st, &[], &mut [&mut rec], 1).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("b: fmi2DoStep returned fmi2Error at t = 0.2"),
            "{msg}"
        );
        assert_eq!(rec.0.len(), 3, "samples up to the last good step are kept");
    }
}
