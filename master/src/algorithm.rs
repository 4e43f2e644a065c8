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
//!
//! Observers see, never touch (libcosim's observer interface is the
//! model): each says once which [`Signal`]s it reads; at each sampling
//! tick the algorithm reads the union of them (one fmi2GetReal per slave
//! for the Real ones) and hands every observer the values of its own
//! signals, read-only. A slave in the middle of a longer step already holds
//! the values of its step's end, so its signals keep their values from the
//! sample at which its last step ended.

use crate::slave::{Slave, Value, VarInfo};
use fmi2_import::CallError;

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
    /// The variable it sets.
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
    /// The slaves, by index (scenario instance order).
    pub slaves: Vec<Box<dyn Slave>>,
    /// Output-to-input connections between them, exchanged by the algorithm.
    pub connections: Vec<Connection>,
    /// Start values set before initialization.
    pub start_values: Vec<(usize, VarInfo, Value)>,
}

/// A signal an observer reads: slave index, variable, column name.
#[derive(Clone, Debug)]
pub struct Signal {
    /// Slave index.
    pub slave: usize,
    /// The variable read.
    pub var: VarInfo,
    /// Column name ("plant.ship.north", or "ship.north" for one FMU).
    pub column: String,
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
        // m·base in nanoseconds, exact; in u64 where it fits (the usual
        // case, and a hardware conversion), else in u128: the same value.
        let ns = match m.checked_mul(self.base_ns) {
            Some(ns) => ns as f64,
            None => (m as u128 * self.base_ns as u128) as f64,
        };
        self.start + ns / 1e9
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

/// Watches a run: reads values, never sets or steps anything.
pub trait Observer {
    /// The signals this observer reads, asked once before the run; the
    /// values passed to [`Observer::sample`] are in this order.
    fn signals(&self) -> Vec<Signal> {
        Vec::new()
    }
    /// Called at each sampling tick (tick 0 after initialization, and the
    /// last tick) with the values of its signals (Integers and Booleans as
    /// numbers).
    fn sample(&mut self, tick: u64, t: f64, values: &[f64]) -> Result<(), String>;
    /// After each sample: a reason to end the run there (the run then ends
    /// as when an FMU ends it, its results complete up to that sample,
    /// with the instance "master" and this message), or None to go on.
    fn stop(&self) -> Option<String> {
        None
    }
    /// Called once when the run ends, also after an error.
    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }
}

/// Reads the observers' signals once per sampling tick.
struct Sampler {
    /// Per observer, the index in `signals` of each of its signals.
    of: Vec<Vec<usize>>,
    /// Per slave: indices in `signals` of its Real signals and their value
    /// references, read with one fmi2GetReal.
    real: Vec<(Vec<usize>, Vec<u32>)>,
    /// The other signals, by slave and type: their indices in `signals`
    /// and their variables, read with one call per group.
    other: Vec<(usize, Vec<usize>, Vec<VarInfo>)>,
    /// The latest values of the signals (NaN until read).
    row: Vec<f64>,
    /// Whether each slave's Real signals, and each group of `other`, have
    /// been read at least once.
    seen: Vec<bool>,
    other_seen: Vec<bool>,
    /// Per observer, its values at this tick.
    views: Vec<Vec<f64>>,
    /// Per observer, the range of `row` that is its values when its
    /// signals lie there in order (then `views` is not filled: the
    /// observer reads `row` itself).
    spans: Vec<Option<std::ops::Range<usize>>>,
    /// Per slave, the range of `row` its Real signals fill when they lie
    /// there in order (read in place, else through `buf`).
    real_spans: Vec<Option<std::ops::Range<usize>>>,
    buf: Vec<f64>,
}

/// The range `a..a + n` when `idx` is `a, a + 1, …` (empty: none).
fn contiguous(idx: &[usize]) -> Option<std::ops::Range<usize>> {
    let a = *idx.first()?;
    idx.iter()
        .enumerate()
        .all(|(j, &k)| k == a + j)
        .then(|| a..a + idx.len())
}

impl Sampler {
    fn new(observers: &[&mut dyn Observer], slaves: usize) -> Sampler {
        let mut signals: Vec<Signal> = Vec::new();
        let mut of = Vec::new();
        for o in observers {
            let mine = o
                .signals()
                .into_iter()
                .map(|s| {
                    match signals.iter().position(|u| {
                        u.slave == s.slave && u.var.vr == s.var.vr && u.var.ty == s.var.ty
                    }) {
                        Some(k) => k,
                        None => {
                            signals.push(s);
                            signals.len() - 1
                        }
                    }
                })
                .collect::<Vec<_>>();
            of.push(mine);
        }
        let mut real = vec![(Vec::new(), Vec::new()); slaves];
        let mut other: Vec<(usize, Vec<usize>, Vec<VarInfo>)> = Vec::new();
        for (k, s) in signals.iter().enumerate() {
            if s.var.ty == fmi2_import::VarType::Real {
                real[s.slave].0.push(k);
                real[s.slave].1.push(s.var.vr);
            } else {
                match other
                    .iter_mut()
                    .find(|g| g.0 == s.slave && g.2[0].ty == s.var.ty)
                {
                    Some(g) => {
                        g.1.push(k);
                        g.2.push(s.var.clone());
                    }
                    None => other.push((s.slave, vec![k], vec![s.var.clone()])),
                }
            }
        }
        let spans: Vec<_> = of.iter().map(|v| contiguous(v)).collect();
        let real_spans = real.iter().map(|(idx, _)| contiguous(idx)).collect();
        let views = of
            .iter()
            .zip(&spans)
            .map(|(v, span)| match span {
                Some(_) => Vec::new(),
                None => vec![f64::NAN; v.len()],
            })
            .collect();
        Sampler {
            row: vec![f64::NAN; signals.len()],
            seen: vec![false; slaves],
            other_seen: vec![false; other.len()],
            of,
            real,
            other,
            views,
            spans,
            real_spans,
            buf: Vec::new(),
        }
    }

    /// Observer `o`'s values as last read.
    fn view(&self, o: usize) -> &[f64] {
        match &self.spans[o] {
            Some(r) => &self.row[r.clone()],
            None => &self.views[o],
        }
    }

    /// Read the signals of the slaves whose step ended now (`fresh`), and
    /// of any other slave not read yet.
    fn read(&mut self, sys: &mut System, fresh: impl Fn(usize) -> bool) -> Result<(), CallError> {
        for (slave, (idx, vrs)) in self.real.iter().enumerate() {
            if idx.is_empty() || (self.seen[slave] && !fresh(slave)) {
                continue;
            }
            self.seen[slave] = true;
            if let Some(r) = &self.real_spans[slave] {
                // In place when the signals lie in order in the row.
                sys.slaves[slave].get_real(vrs, &mut self.row[r.clone()])?;
                continue;
            }
            self.buf.resize(vrs.len(), 0.0);
            sys.slaves[slave].get_real(vrs, &mut self.buf)?;
            for (&k, v) in idx.iter().zip(&self.buf) {
                self.row[k] = *v;
            }
        }
        for ((slave, idx, vars), seen) in self.other.iter().zip(&mut self.other_seen) {
            if *seen && !fresh(*slave) {
                continue;
            }
            *seen = true;
            self.buf.resize(vars.len(), 0.0);
            sys.slaves[*slave].get_numbers(vars, &mut self.buf)?;
            for (&k, v) in idx.iter().zip(&self.buf) {
                self.row[k] = *v;
            }
        }
        for ((view, idx), span) in self.views.iter_mut().zip(&self.of).zip(&self.spans) {
            if span.is_none() {
                for (x, &k) in view.iter_mut().zip(idx) {
                    *x = self.row[k];
                }
            }
        }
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
    /// Per connection between two Real variables, its latest published
    /// value (after its unit conversion).
    reals: Vec<f64>,
    /// Per other connection, its latest published value.
    values: Vec<Value>,
    /// Per connection, whether it was published since it was last fed:
    /// an FMU input keeps its value until set again, so only these are set.
    fresh: Vec<bool>,
    /// Per slave, its outgoing connections grouped by consumer.
    out: Vec<Vec<OutGroup>>,
    /// Per slave, its incoming Real-to-Real connections with the value
    /// reference each sets, and its other incoming connections.
    inc_real: Vec<Vec<(usize, u32)>>,
    inc_other: Vec<Vec<usize>>,
    /// Per slave, whether any of its incoming connections is fresh (a
    /// feed with none has nothing to set).
    inputs_fresh: Vec<bool>,
    /// Scratch for one call's value references and Real values.
    vrs: Vec<u32>,
    buf: Vec<f64>,
    picked: Vec<usize>,
}

/// One slave's outgoing connections to one consumer: the Real-to-Real
/// ones (read with one fmi2GetReal per publication, with the other
/// groups that are due) and the others (one by one).
struct OutGroup {
    to: usize,
    real: Vec<usize>,
    real_vrs: Vec<u32>,
    other: Vec<usize>,
}

/// Whether a connection goes the Real path (Real output to Real input).
fn real_to_real(c: &Connection) -> bool {
    c.from_var.ty == fmi2_import::VarType::Real && c.to_var.ty == fmi2_import::VarType::Real
}

impl Cache {
    fn new(sys: &System) -> Cache {
        let n = sys.slaves.len();
        let mut out: Vec<Vec<OutGroup>> = (0..n).map(|_| Vec::new()).collect();
        let mut inc_real = vec![Vec::new(); n];
        let mut inc_other = vec![Vec::new(); n];
        for (k, c) in sys.connections.iter().enumerate() {
            let groups = &mut out[c.from];
            let g = match groups.iter().position(|g| g.to == c.to) {
                Some(g) => g,
                None => {
                    groups.push(OutGroup {
                        to: c.to,
                        real: Vec::new(),
                        real_vrs: Vec::new(),
                        other: Vec::new(),
                    });
                    groups.len() - 1
                }
            };
            if real_to_real(c) {
                groups[g].real.push(k);
                groups[g].real_vrs.push(c.from_var.vr);
                inc_real[c.to].push((k, c.to_var.vr));
            } else {
                groups[g].other.push(k);
                inc_other[c.to].push(k);
            }
        }
        Cache {
            reals: vec![0.0; sys.connections.len()],
            values: vec![Value::Real(0.0); sys.connections.len()],
            fresh: vec![true; sys.connections.len()],
            inputs_fresh: vec![true; n],
            out,
            inc_real,
            inc_other,
            vrs: Vec::new(),
            buf: Vec::new(),
            picked: Vec::new(),
        }
    }

    /// Set `slave`'s connected inputs again at its next feed, published or
    /// not (something else may have set them: an event, an input source).
    fn refresh_inputs_of(&mut self, slave: usize) {
        for &(k, _) in &self.inc_real[slave] {
            self.fresh[k] = true;
        }
        for &k in &self.inc_other[slave] {
            self.fresh[k] = true;
        }
        self.inputs_fresh[slave] = true;
    }
}

/// Publish the outputs of `slave` to the consumers that `wanted` picks:
/// the Real ones with one fmi2GetReal, the others one by one.
fn publish_if(
    sys: &mut System,
    cache: &mut Cache,
    slave: usize,
    wanted: impl Fn(usize) -> bool,
) -> Result<(), CallError> {
    cache.picked.clear();
    cache.vrs.clear();
    for g in &cache.out[slave] {
        if !wanted(g.to) {
            continue;
        }
        cache.inputs_fresh[g.to] = true;
        cache.picked.extend_from_slice(&g.real);
        cache.vrs.extend_from_slice(&g.real_vrs);
        for &k in &g.other {
            let c = &sys.connections[k];
            let v = sys.slaves[slave].get_value(&c.from_var)?;
            cache.values[k] = match (v, c.convert) {
                (Value::Real(x), Some((a, b))) => Value::Real(a * x + b),
                (v, _) => v,
            };
            cache.fresh[k] = true;
        }
    }
    if !cache.vrs.is_empty() {
        cache.buf.resize(cache.vrs.len(), 0.0);
        sys.slaves[slave].get_real(&cache.vrs, &mut cache.buf)?;
        for (&k, &x) in cache.picked.iter().zip(&cache.buf) {
            cache.reals[k] = match sys.connections[k].convert {
                Some((a, b)) => a * x + b,
                None => x,
            };
            cache.fresh[k] = true;
        }
    }
    Ok(())
}

fn publish(sys: &mut System, cache: &mut Cache, slave: usize) -> Result<(), CallError> {
    publish_if(sys, cache, slave, |_| true)
}

/// Which of several periodic things (slaves stepping every r ticks, the
/// sampling) are due at the current tick, kept by countdown: thing i is
/// due at the ticks m ≡ 0 mod r_i, the first [`Countdown::tick`] being
/// tick 0.
struct Countdown {
    ratios: Vec<u64>,
    /// Ticks left until each is due again, as of the current tick.
    until: Vec<u64>,
    due: Vec<bool>,
}

impl Countdown {
    fn new(ratios: impl Iterator<Item = u64>) -> Countdown {
        let ratios: Vec<u64> = ratios.map(|r| r.max(1)).collect();
        let n = ratios.len();
        Countdown {
            ratios,
            until: vec![0; n],
            due: vec![false; n],
        }
    }

    /// Move to the next tick.
    fn tick(&mut self) {
        for ((due, until), r) in self.due.iter_mut().zip(&mut self.until).zip(&self.ratios) {
            *due = *until == 0;
            *until = if *due { r - 1 } else { *until - 1 };
        }
    }

    /// Whether thing i is due at the current tick.
    fn due(&self, i: usize) -> bool {
        self.due[i]
    }

    /// Ticks from the current one to thing i's next due tick (0: now).
    fn wait(&self, i: usize) -> u64 {
        if self.due[i] {
            0
        } else {
            self.until[i] + 1
        }
    }
}

/// Whether a value published at tick `m` by a slave stepping every
/// `r_from` ticks is read before its next publication: its consumer,
/// stepping every `r_to`, is due at some tick in [m, m + r_from). The
/// rule the run loop keeps with [`Countdown::wait`] (tested against this).
#[cfg(test)]
fn read_before_next(m: u64, r_from: u64, r_to: u64) -> bool {
    m.div_ceil(r_to) * r_to < m + r_from
}

/// Set the inputs of `slave` whose connections were published since they
/// were last fed: the Real ones with one fmi2SetReal, the others one by one.
fn feed(sys: &mut System, cache: &mut Cache, slave: usize) -> Result<(), CallError> {
    if !cache.inputs_fresh[slave] {
        return Ok(());
    }
    cache.inputs_fresh[slave] = false;
    cache.vrs.clear();
    cache.buf.clear();
    for &(k, vr) in &cache.inc_real[slave] {
        if cache.fresh[k] {
            cache.fresh[k] = false;
            cache.vrs.push(vr);
            cache.buf.push(cache.reals[k]);
        }
    }
    for &k in &cache.inc_other[slave] {
        if cache.fresh[k] {
            cache.fresh[k] = false;
            sys.slaves[slave].set_value(&sys.connections[k].to_var, &cache.values[k])?;
        }
    }
    if !cache.vrs.is_empty() {
        sys.slaves[slave].set_real(&cache.vrs, &cache.buf)?;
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

/// The run loop itself. Reads better whole: it is the documented call
/// order (setup, start values, initialization, initial exchange, then per
/// tick publish → sample → events → feed → step) in the order it runs, and
/// the hot loop, whose pieces share a dozen scratch buffers that splitting
/// would pass between functions on every tick.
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
    let mut cache = Cache::new(sys);
    for _ in 0..n.max(1) {
        for i in 0..n {
            publish(sys, &mut cache, i)?;
        }
        for i in 0..n {
            cache.refresh_inputs_of(i);
            feed(sys, &mut cache, i)?;
        }
    }
    for s in sys.slaves.iter_mut() {
        s.exit_init()?;
    }
    for i in 0..n {
        publish(sys, &mut cache, i)?;
    }
    let mut sampler = Sampler::new(observers, n);
    let mut ev = events.to_vec();
    ev.sort_by_key(|e| e.tick);
    let mut next_event = 0;
    let order: Vec<usize> = match &st.method {
        Method::Jacobi => (0..n).collect(),
        Method::GaussSeidel(o) => o.clone(),
    };
    // Per slave, whether it steps at this tick (m a multiple of its ratio),
    // and whether this tick is sampled: kept by countdown rather than a
    // division per slave and tick. Entry n is the sampling interval.
    let mut clock = Countdown::new(st.ratios.iter().copied().chain([interval]));
    // The time of this tick and of the next (the end of a one-tick step),
    // each computed once.
    let mut t_next = st.time(0);
    // The time of the last sample taken.
    let mut sampled_at = f64::NEG_INFINITY;
    for m in 0..=st.ticks {
        let t = t_next;
        t_next = st.time(m + 1);
        let end = |i: usize| {
            if st.ratios[i] == 1 {
                t_next
            } else {
                st.time(m + st.ratios[i])
            }
        };
        clock.tick();
        let due = |i: usize| clock.due(i);
        let sample = clock.due(n);
        if m > 0 && matches!(st.method, Method::Jacobi) {
            // Only what a consumer reads before the next publication: a
            // plant stepping every tick is read by a controller stepping
            // every fifth at that fifth tick only.
            // (Its consumer waits fewer ticks for its next step than the
            // producer's ratio: read_before_next, without a division.)
            for i in 0..n {
                let r = st.ratios[i];
                if due(i) && cache.out[i].iter().any(|g| clock.wait(g.to) < r) {
                    publish_if(sys, &mut cache, i, |to| clock.wait(to) < r)?;
                }
            }
        }
        if sample || m == st.ticks {
            sampled_at = t;
            sampler.read(sys, due)?;
            for (k, o) in observers.iter_mut().enumerate() {
                o.sample(m, t, sampler.view(k))
                    .map_err(RunError::Observer)?;
            }
            if m < st.ticks {
                if let Some(message) = observers.iter().find_map(|o| o.stop()) {
                    outcome.ended = Some(Ended {
                        instance: "master".into(),
                        time: t,
                        message,
                    });
                    break;
                }
            }
        }
        if m == st.ticks {
            break;
        }
        for inp in inputs.iter_mut() {
            inp.apply(m, t, sys)?;
        }
        if !inputs.is_empty() {
            // An input source may set a connected input; the connection
            // then sets it back before the step, as it always has.
            for i in 0..n {
                cache.refresh_inputs_of(i);
            }
        }
        while next_event < ev.len() && ev[next_event].tick <= m {
            let e = &ev[next_event];
            sys.slaves[e.slave].set_value(&e.var, &e.value)?;
            cache.refresh_inputs_of(e.slave);
            next_event += 1;
        }
        match &st.method {
            Method::Jacobi => {
                for &i in &order {
                    // (The freshness test here too: most ticks feed nothing.)
                    if due(i) && cache.inputs_fresh[i] {
                        feed(sys, &mut cache, i)?;
                    }
                }
                for &i in &order {
                    if due(i) {
                        let h = end(i) - t;
                        step(sys, i, t, h, &mut outcome)?;
                    }
                }
            }
            Method::GaussSeidel(_) => {
                for &i in &order {
                    if due(i) {
                        feed(sys, &mut cache, i)?;
                        let h = end(i) - t;
                        step(sys, i, t, h, &mut outcome)?;
                        if outcome.ended.is_some() {
                            break;
                        }
                        publish(sys, &mut cache, i)?;
                    }
                }
            }
        }
        if let Some(e) = &outcome.ended {
            // As fmpy: a last sample at the time the ending slave reached
            // (inside its step, or at its start when that tick was not
            // sampled), if later than the last sample.
            let i = sys.slaves.iter().position(|s| s.name() == e.instance);
            let reached = i.and_then(|i| sys.slaves[i].last_successful_time());
            if let Some(te) = reached.filter(|te| te.is_finite() && *te > sampled_at) {
                for i in 0..n {
                    publish(sys, &mut cache, i)?;
                }
                sampler.read(sys, |_| true)?;
                for (k, o) in observers.iter_mut().enumerate() {
                    o.sample(m + 1, te, sampler.view(k))
                        .map_err(RunError::Observer)?;
                }
            }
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
#[inline]
fn step(sys: &mut System, i: usize, t: f64, h: f64, outcome: &mut Outcome) -> Result<(), RunError> {
    match sys.slaves[i].do_step(t, h) {
        Ok(()) => Ok(()),
        Err(e) => step_failed(sys, i, t, e, outcome),
    }
}

/// [`step`] after the slave refused: the end of the simulation, or the error.
#[cold]
#[inline(never)]
fn step_failed(
    sys: &mut System,
    i: usize,
    t: f64,
    e: CallError,
    outcome: &mut Outcome,
) -> Result<(), RunError> {
    if e.is(fmi2_sys::Status::Discard) && sys.slaves[i].terminated() {
        if outcome.ended.is_none() {
            outcome.ended = Some(Ended {
                instance: sys.slaves[i].name().to_string(),
                time: t,
                message: e.messages.join(" | "),
            });
        }
        return Ok(());
    }
    Err(e.into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_import::VarType;

    /// A scripted slave for unit tests: its output `y` is `gain · u` of its
    /// input `u` as sampled at the start of each step, plus the step count in
    /// `n`; it records every call.
    pub struct MockSlave {
        name: String,
        vars: Vec<VarInfo>,
        /// Values by value reference: 0 = u (input), 1 = y (output), 2 = n (output), 3 = gain (parameter).
        pub values: [f64; 4],
        /// Calls as text, in order ("do_step 0 0.1", …).
        pub calls: Vec<String>,
        /// Fail with fmi2Error at this step count.
        pub fail_at: Option<u64>,
        in_init: bool,
    }

    impl MockSlave {
        /// A mock with `y = gain · u`.
        pub fn new(name: &str, gain: f64) -> MockSlave {
            let v = |n: &str, vr: u32, c: &str, var: &str| VarInfo {
                name: n.into(),
                vr,
                ty: VarType::Real,
                causality: fmi2_import::Causality::parse(c).unwrap(),
                variability: fmi2_import::Variability::parse(var).unwrap(),
                unit: None,
            };
            MockSlave {
                name: name.into(),
                vars: vec![
                    v("u", 0, "input", "continuous"),
                    v("y", 1, "output", "continuous"),
                    v("n", 2, "output", "discrete"),
                    v("gain", 3, "parameter", "tunable"),
                ],
                values: [0.0, 0.0, 0.0, gain],
                calls: vec![],
                fail_at: None,
                in_init: false,
            }
        }
    }

    impl Slave for MockSlave {
        fn name(&self) -> &str {
            &self.name
        }
        fn variables(&self) -> &[VarInfo] {
            &self.vars
        }
        fn setup(&mut self, start: f64, _stop: Option<f64>) -> Result<(), CallError> {
            self.calls.push(format!("setup {start}"));
            Ok(())
        }
        fn enter_init(&mut self) -> Result<(), CallError> {
            self.calls.push("enter_init".into());
            self.in_init = true;
            self.values[1] = self.values[3] * self.values[0];
            Ok(())
        }
        fn exit_init(&mut self) -> Result<(), CallError> {
            self.calls.push("exit_init".into());
            self.in_init = false;
            self.values[1] = self.values[3] * self.values[0];
            Ok(())
        }
        fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), CallError> {
            self.calls.push(format!("set_real {vr:?} {v:?}"));
            for (r, x) in vr.iter().zip(v) {
                self.values[*r as usize] = *x;
            }
            if self.in_init {
                self.values[1] = self.values[3] * self.values[0];
            }
            Ok(())
        }
        fn get_real(&mut self, vr: &[u32], v: &mut [f64]) -> Result<(), CallError> {
            for (r, x) in vr.iter().zip(v.iter_mut()) {
                *x = self.values[*r as usize];
            }
            Ok(())
        }
        fn set_value(&mut self, var: &VarInfo, v: &Value) -> Result<(), CallError> {
            self.calls
                .push(format!("set_value {} {}", var.vr, v.as_f64()));
            self.values[var.vr as usize] = v.as_f64();
            if self.in_init {
                // Outputs are calculated in initialization mode, as an FMU's are.
                self.values[1] = self.values[3] * self.values[0];
            }
            Ok(())
        }
        fn get_value(&mut self, var: &VarInfo) -> Result<Value, CallError> {
            Ok(Value::Real(self.values[var.vr as usize]))
        }
        fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
            self.calls.push(format!("do_step {t} {h}"));
            if self.fail_at == Some(self.values[2] as u64) {
                return Err(CallError {
                    instance: self.name.clone(),
                    call: "fmi2DoStep",
                    status: fmi2_import::Returned::Status(fmi2_sys::Status::Error),
                    time: t,
                    messages: vec!["mock failure".into()],
                });
            }
            self.values[1] = self.values[3] * self.values[0];
            self.values[2] += 1.0;
            Ok(())
        }
        fn terminate(&mut self) -> Result<(), CallError> {
            self.calls.push("terminate".into());
            Ok(())
        }
    }

    /// Records vr 1 and 2 of each of `n` mock slaves.
    struct Rec(Vec<(u64, f64, Vec<f64>)>, usize);
    impl Observer for Rec {
        fn signals(&self) -> Vec<Signal> {
            let m = MockSlave::new("m", 1.0);
            (0..self.1)
                .flat_map(|slave| {
                    m.variables()
                        .iter()
                        .filter(|v| v.vr == 1 || v.vr == 2)
                        .map(move |v| Signal {
                            slave,
                            var: v.clone(),
                            column: format!("{slave}.{}", v.name),
                        })
                        .collect::<Vec<_>>()
                })
                .collect()
        }
        fn sample(&mut self, tick: u64, t: f64, values: &[f64]) -> Result<(), String> {
            self.0.push((tick, t, values.to_vec()));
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
        };
        let u = sys.slaves[0].variables()[0].clone();
        sys.start_values.push((0, u, Value::Real(1.0)));
        sys
    }

    /// A slave that logs its calls (sets, gets, steps) into a shared vector.
    struct Logged(std::sync::Arc<std::sync::Mutex<Vec<String>>>, MockSlave);
    impl Slave for Logged {
        fn name(&self) -> &str {
            self.1.name()
        }
        fn variables(&self) -> &[VarInfo] {
            self.1.variables()
        }
        fn setup(&mut self, s: f64, e: Option<f64>) -> Result<(), CallError> {
            self.1.setup(s, e)
        }
        fn enter_init(&mut self) -> Result<(), CallError> {
            self.1.enter_init()
        }
        fn exit_init(&mut self) -> Result<(), CallError> {
            self.1.exit_init()
        }
        fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), CallError> {
            let r = self.1.set_real(vr, v);
            self.0
                .lock()
                .unwrap()
                .push(self.1.calls.last().unwrap().clone());
            r
        }
        fn get_real(&mut self, vr: &[u32], v: &mut [f64]) -> Result<(), CallError> {
            self.0.lock().unwrap().push(format!("get_real {vr:?}"));
            self.1.get_real(vr, v)
        }
        fn set_value(&mut self, var: &VarInfo, v: &Value) -> Result<(), CallError> {
            let r = self.1.set_value(var, v);
            self.0
                .lock()
                .unwrap()
                .push(self.1.calls.last().unwrap().clone());
            r
        }
        fn get_value(&mut self, var: &VarInfo) -> Result<Value, CallError> {
            self.0.lock().unwrap().push(format!("get_value {}", var.vr));
            self.1.get_value(var)
        }
        fn get_numbers(&mut self, vars: &[VarInfo], out: &mut [f64]) -> Result<(), CallError> {
            let what = format!("get_numbers {:?} {}", vars[0].ty, vars.len());
            self.0.lock().unwrap().push(what);
            crate::slave::numbers_one_by_one(&mut self.1, vars, out)
        }
        fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
            self.0.lock().unwrap().push(format!("do_step {t}"));
            self.1.do_step(t, h)
        }
        fn terminate(&mut self) -> Result<(), CallError> {
            self.1.terminate()
        }
    }

    /// An FMU input keeps its value until it is set again (FMI 2.0), so a
    /// connection sets its consumer's input only after a publication: a
    /// consumer stepping every tick fed by a producer stepping every third
    /// gets its input at ticks 0, 3, 6 (once each, one fmi2SetReal), not
    /// before every step, and holds the same values as before. An event
    /// that sets the connected input is overwritten by the connection at
    /// the consumer's next step, as when every step set it.
    #[test]
    fn connected_inputs_are_set_only_after_a_publication() {
        let log = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let mut sys = chain();
        let b = MockSlave::new("b", 3.0);
        let u = b.variables()[0].clone();
        sys.slaves[1] = Box::new(Logged(log.clone(), b));
        let st = stepping(0.0, 8, vec![3, 1], Method::Jacobi);
        let ev = [Event {
            tick: 4,
            slave: 1,
            var: u,
            value: Value::Real(99.0),
        }];
        let mut rec = Rec(vec![], 2);
        run(&mut sys, &st, &ev, &mut [&mut rec], 1).unwrap();
        let calls = log.lock().unwrap().clone();
        let after_init: Vec<&String> = calls
            .iter()
            .skip_while(|c| !c.starts_with("do_step"))
            .filter(|c| c.starts_with("set_"))
            .collect();
        assert_eq!(
            after_init,
            [
                "set_real [0] [2.0]", // tick 3: a published y = 2·1
                "set_value 0 99",     // tick 4: the event
                "set_real [0] [2.0]", // tick 4: the connection sets it back
                "set_real [0] [2.0]", // tick 6: a published again
            ],
            "{calls:?}"
        );
        // b's input was 2 at every step: its output 3·2 throughout.
        assert!(rec.0.iter().all(|r| r.2[2] == 6.0), "{:?}", rec.0);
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
            let mut rec = Rec(vec![], 2);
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
        let mut rec = Rec(vec![], 2);
        run(&mut sys, &st, &ev, &mut [&mut rec], 1).unwrap();
        // tick 1: a steps with u = 10 → y_a = 20 at tick 2; b steps at tick 2 with 20 → 60 at tick 3.
        let yb: Vec<f64> = rec.0.iter().map(|r| r.2[2]).collect();
        assert_eq!(yb, vec![6.0, 6.0, 6.0, 60.0, 60.0]);
        let mut sys = chain();
        let st = stepping(0.0, 4, vec![1, 1], Method::GaussSeidel(vec![0, 1]));
        let mut rec = Rec(vec![], 2);
        run(&mut sys, &st, &ev, &mut [&mut rec], 1).unwrap();
        let yb: Vec<f64> = rec.0.iter().map(|r| r.2[2]).collect();
        assert_eq!(yb, vec![6.0, 6.0, 60.0, 60.0, 60.0]);
    }

    /// Recorded Integer and Boolean signals are read in groups of one slave
    /// and one type, one `get_numbers` call per group and sample (for an FMU
    /// one fmi2GetInteger or fmi2GetBoolean), with the values of that tick.
    /// Observers get their own signals in their own order, whichever way
    /// the sampler reads them: a slave's Real signals interleaved with an
    /// Integer one (read through the scratch), an observer whose signals lie
    /// in order in the row (handed the row itself) and one whose do not
    /// (gathered).
    #[test]
    fn observers_get_their_own_signals_in_their_own_order() {
        struct Obs(Vec<(usize, u32, VarType)>, Vec<Vec<f64>>);
        impl Observer for Obs {
            fn signals(&self) -> Vec<Signal> {
                let proto = MockSlave::new("m", 1.0).variables()[1].clone();
                self.0
                    .iter()
                    .map(|&(slave, vr, ty)| Signal {
                        slave,
                        var: VarInfo {
                            vr,
                            ty,
                            ..proto.clone()
                        },
                        column: format!("{slave}.{vr}.{ty:?}"),
                    })
                    .collect()
            }
            fn sample(&mut self, _tick: u64, _t: f64, v: &[f64]) -> Result<(), String> {
                self.1.push(v.to_vec());
                Ok(())
            }
        }
        let u = MockSlave::new("m", 1.0).variables()[0].clone();
        let mut sys = System {
            slaves: vec![
                Box::new(MockSlave::new("a", 2.0)),
                Box::new(MockSlave::new("b", 3.0)),
            ],
            connections: vec![],
            start_values: vec![(0, u.clone(), Value::Real(1.0)), (1, u, Value::Real(1.0))],
        };
        // a.y, a.n (Integer), a.n (Real), b.y: a's Reals not in order.
        let mut first = Obs(
            vec![
                (0, 1, VarType::Real),
                (0, 2, VarType::Integer),
                (0, 2, VarType::Real),
                (1, 1, VarType::Real),
            ],
            vec![],
        );
        // b.y, a.n, a.y: in the row, backwards (gathered).
        let mut backwards = Obs(
            vec![
                (1, 1, VarType::Real),
                (0, 2, VarType::Real),
                (0, 1, VarType::Real),
            ],
            vec![],
        );
        // a.n, b.y: in the row, in order (the row itself).
        let mut in_order = Obs(vec![(0, 2, VarType::Real), (1, 1, VarType::Real)], vec![]);
        let st = stepping(0.0, 3, vec![1, 1], Method::Jacobi);
        run(
            &mut sys,
            &st,
            &[],
            &mut [&mut first, &mut backwards, &mut in_order],
            1,
        )
        .unwrap();
        // y = gain · u (u = 1 from the start), n = the step count.
        let expected: Vec<Vec<f64>> = (0..=3)
            .map(|k| vec![2.0, k as f64, k as f64, 3.0])
            .collect();
        assert_eq!(first.1, expected);
        let pick = |idx: &[usize]| -> Vec<Vec<f64>> {
            expected
                .iter()
                .map(|r| idx.iter().map(|&i| r[i]).collect())
                .collect()
        };
        assert_eq!(backwards.1, pick(&[3, 2, 0]));
        assert_eq!(in_order.1, pick(&[2, 3]));
    }

    #[test]
    fn non_real_signals_are_read_in_groups_per_slave_and_type() {
        // The step count n (vr 2) seen as two Integer signals and one
        // Boolean (any of its bits would do: the mock returns the number).
        struct Typed(Vec<Vec<f64>>);
        impl Observer for Typed {
            fn signals(&self) -> Vec<Signal> {
                let n = MockSlave::new("m", 1.0).variables()[2].clone();
                let sig = |name: &str, vr: u32, ty: VarType| Signal {
                    slave: 0,
                    var: VarInfo {
                        name: name.into(),
                        vr,
                        ty,
                        ..n.clone()
                    },
                    column: name.into(),
                };
                vec![
                    sig("n_int", 2, VarType::Integer),
                    sig("gain_int", 3, VarType::Integer),
                    sig("n_bool", 2, VarType::Boolean),
                ]
            }
            fn sample(&mut self, _tick: u64, _t: f64, v: &[f64]) -> Result<(), String> {
                self.0.push(v.to_vec());
                Ok(())
            }
        }
        let log = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let mut sys = System {
            slaves: vec![Box::new(Logged(log.clone(), MockSlave::new("a", 2.0)))],
            connections: vec![],
            start_values: vec![],
        };
        let st = stepping(0.0, 3, vec![1], Method::Jacobi);
        let mut obs = Typed(vec![]);
        run(&mut sys, &st, &[], &mut [&mut obs], 1).unwrap();
        assert_eq!(
            obs.0,
            (0..=3)
                .map(|k| vec![k as f64, 2.0, k as f64])
                .collect::<Vec<_>>()
        );
        // Four samples, two groups each: (Integer, 2 signals), (Boolean, 1),
        // and no value read one by one.
        let log = log.lock().unwrap();
        let reads: Vec<&String> = log.iter().filter(|c| c.starts_with("get_")).collect();
        assert_eq!(
            reads,
            ["get_numbers Integer 2", "get_numbers Boolean 1"].repeat(4),
            "{log:?}"
        );
    }

    #[test]
    fn multi_rate_steps_slow_slaves_at_their_ratio() {
        let mut sys = chain();
        let st = stepping(1.0, 10, vec![1, 5], Method::Jacobi);
        let mut rec = Rec(vec![], 2);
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
        let mut rec = Rec(vec![], 2);
        let e = run(&mut sys, &st, &[], &mut [&mut rec], 1).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("b: fmi2DoStep returned fmi2Error at t = 0.2"),
            "{msg}"
        );
        assert_eq!(rec.0.len(), 3, "samples up to the last good step are kept");
    }

    /// Several observers of the same variables: the algorithm reads them
    /// once per sample, one fmi2GetReal per slave, and hands each observer
    /// its own signals in its own order.
    #[test]
    fn observers_share_one_read_per_slave_and_sample() {
        let log = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let a = MockSlave::new("a", 2.0);
        let u = a.variables()[0].clone();
        let mut sys = System {
            slaves: vec![Box::new(Logged(log.clone(), a))],
            connections: vec![],
            start_values: vec![(0, u, Value::Real(1.0))],
        };
        struct Obs(Vec<u32>, Vec<Vec<f64>>);
        impl Observer for Obs {
            fn signals(&self) -> Vec<Signal> {
                let m = MockSlave::new("m", 1.0);
                self.0
                    .iter()
                    .map(|&vr| Signal {
                        slave: 0,
                        var: m.variables()[vr as usize].clone(),
                        column: vr.to_string(),
                    })
                    .collect()
            }
            fn sample(&mut self, _tick: u64, _t: f64, values: &[f64]) -> Result<(), String> {
                self.1.push(values.to_vec());
                Ok(())
            }
        }
        let (mut o1, mut o2) = (Obs(vec![1, 2], vec![]), Obs(vec![2, 1, 1], vec![]));
        let st = stepping(0.0, 3, vec![1], Method::Jacobi);
        run(&mut sys, &st, &[], &mut [&mut o1, &mut o2], 1).unwrap();
        let reads: Vec<String> = log
            .lock()
            .unwrap()
            .iter()
            .filter(|c| c.starts_with("get_real [1, 2]"))
            .cloned()
            .collect();
        assert_eq!(
            reads.len(),
            4,
            "one read per sample (ticks 0..=3): {reads:?}"
        );
        assert_eq!(o1.1.len(), 4);
        for (a, b) in o1.1.iter().zip(&o2.1) {
            assert_eq!(
                vec![a[1], a[0], a[0]],
                *b,
                "each observer gets its own order"
            );
        }
        assert_eq!(o1.1[3], vec![2.0, 3.0], "y = 2u, three steps");
    }

    /// A slave in the middle of a longer step already holds its step's end;
    /// observers keep the values of the sample at which its step ended.
    #[test]
    fn a_slow_slaves_values_are_held_between_its_steps() {
        let mut sys = chain();
        let st = stepping(0.0, 10, vec![1, 5], Method::Jacobi);
        let mut rec = Rec(vec![], 2);
        run(&mut sys, &st, &[], &mut [&mut rec], 1).unwrap();
        // b's step count (vr 2): 0 at ticks 0..4, 1 at 5..9, 2 at 10;
        // unheld, ticks 1..4 would already show 1 (its step to tick 5).
        let nb: Vec<f64> = rec.0.iter().map(|r| r.2[3]).collect();
        assert_eq!(
            nb,
            vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0]
        );
        let na: Vec<f64> = rec.0.iter().map(|r| r.2[1]).collect();
        assert_eq!(na, (0..=10).map(|k| k as f64).collect::<Vec<_>>());
    }

    /// The countdown is the division rule: due at multiples of the ratio,
    /// and a consumer's wait below the producer's ratio exactly when
    /// [`read_before_next`] says the value is read before the next
    /// publication.
    #[test]
    fn the_countdown_keeps_the_division_rule() {
        let ratios: Vec<u64> = (1..8).collect();
        let mut c = Countdown::new(ratios.iter().copied());
        for m in 0..120u64 {
            c.tick();
            for (i, &r_to) in ratios.iter().enumerate() {
                assert_eq!(c.due(i), m % r_to == 0, "{m} {r_to}");
                for &r_from in &ratios {
                    if m % r_from == 0 {
                        assert_eq!(
                            c.wait(i) < r_from,
                            read_before_next(m, r_from, r_to),
                            "{m} {r_from} {r_to}"
                        );
                    }
                }
            }
        }
    }

    /// The publication rule against brute force: a value published at m is
    /// read before the next publication iff the consumer is due at some
    /// tick of [m, m + r_from).
    #[test]
    fn a_value_is_published_when_a_consumer_reads_it_before_the_next() {
        for r_from in 1..8u64 {
            for r_to in 1..8u64 {
                for m in (0..60u64).filter(|m| m % r_from == 0) {
                    let brute = (m..m + r_from).any(|j| j % r_to == 0);
                    assert_eq!(
                        read_before_next(m, r_from, r_to),
                        brute,
                        "{m} {r_from} {r_to}"
                    );
                }
            }
        }
    }
}
