//! The plant's step and outputs and the controller's sample allocate
//! nothing once a run is under way (issue 14: no allocation in the step):
//! every allocation on the test's thread is counted by a global allocator
//! while the closed loop of the storm runs in-process. Its own test binary,
//! so that the counting allocator serves this test alone.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting the allocations of each thread.
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is passed to the system allocator unchanged; the
// counter is a thread-local Cell with a constant initializer (touching it
// allocates nothing and registers no destructor).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(|c| c.get())
}

/// Ten minutes of the storm's closed loop to warm up (the scratch buffers
/// reach their sizes, the direction slice is made), then ten more minutes
/// counted: the plant's steps (every 0.1 s), its outputs and the
/// controller's samples (every 0.5 s) allocate nothing. The count must be
/// exactly zero: one allocation per step or sample would be 6,000 or
/// 1,200 of them.
#[test]
fn the_closed_loop_allocates_nothing_once_running() {
    let p = dp_plant::plant::Params::default();
    let (plant, ctrl, cp) = dp_tests::models(p.clone());
    let mut s = plant.init(0.0);
    let mut cs = dp_controller::controller::State::default();
    let mut o = plant.outputs(&s, &p);
    let mut run = |from: u64, to: u64, s: &mut dp_plant::plant::State| {
        for k in from..to {
            ctrl.sample(&mut cs, &cp, &dp_tests::sensor_inputs(&o));
            let cmd = cs.out.pitch;
            for j in 1..=5 {
                plant.step(s, &p, &cmd, (k * 5 + j) as f64 * 0.1);
            }
            o = plant.outputs(s, &p);
        }
    };
    run(0, 1200, &mut s);
    let before = allocations();
    run(1200, 2400, &mut s);
    let during = allocations() - before;
    assert!(s.t > 1199.0, "ran to {} s", s.t);
    assert_eq!(during, 0, "allocations in ten minutes of the closed loop");
}

/// Allocations on this thread of `dp_master::algorithm::run` on the storm
/// scenario for `stop` seconds, recording into a CSV file as `dp-master
/// run` does (every 0.5 s, as the storm file says). The FMUs' own allocations (their binaries have
/// their own allocator) are not counted: only the master's.
fn master_run_allocations(stop: f64) -> u64 {
    let root = dp_tests::root();
    let file = root.join("scenarios/storm.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let text = text.replace("stop = 3600.0", &format!("stop = {stop:.1}"));
    assert!(
        text.contains(&format!("stop = {stop:.1}")),
        "the storm's stop time moved"
    );
    let sc = dp_master::scenario::Scenario::parse(&text, &file).unwrap();
    let mut b = dp_master::scenario::build(&sc, &[]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut rec =
        dp_master::record::CsvRecorder::create(&dir.path().join("results.csv"), b.signals.clone())
            .unwrap();
    let before = allocations();
    dp_master::algorithm::run(
        &mut b.system,
        &b.stepping,
        &b.events,
        &mut [&mut rec],
        b.interval,
    )
    .unwrap();
    allocations() - before
}

/// The master's run loop (publishing, feeding, stepping, sampling, the
/// CSV recorder) allocates nothing per tick: ten minutes more of the storm
/// (6,000 plant steps, 1,200 controller steps, 1,200 samples) cost exactly
/// as many allocations as none (the run's set-up: the exchange tables, the
/// sampler's, the scratch buffers reaching their sizes). One allocation per
/// sample would be 1,200 more.
#[test]
fn the_masters_run_loop_allocates_nothing_per_tick() {
    let short = master_run_allocations(60.0);
    let long = master_run_allocations(660.0);
    assert_eq!(
        long, short,
        "allocations of the master's run: {short} for 60 s, {long} for 660 s"
    );
}
