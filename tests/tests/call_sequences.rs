//! Random FMI call sequences through the C ABI: whatever an importer does,
//! every call returns a valid status, nothing panics across the boundary,
//! and a legal sequence after fmi2Reset still works.

use dp_tests::fmu;
use fmi2_import::Fmu;

/// A small deterministic generator (the test must be repeatable).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn pick(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

#[test]
fn random_call_sequences_never_crash_and_reset_recovers() {
    for id in [
        "oscillator",
        "dp_controller",
        "dp_controller_modern",
        "dp_plant",
    ] {
        let f = Fmu::load(fmu(id)).unwrap();
        let reals: Vec<u32> =
            f.md.variables
                .iter()
                .filter(|v| v.ty == fmi2_import::VarType::Real)
                .map(|v| v.vr)
                .collect();
        let mut rng = Lcg(42);
        // Fewer rounds under valgrind (the test command sets it).
        let rounds: u32 = std::env::var("DP_CALL_SEQ_ROUNDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(20);
        for round in 0..rounds {
            let mut i = f.instantiate("fuzz", false).unwrap();
            let api = i.api() as *const fmi2_import::Api;
            let c = i.raw();
            let mut t = 0.0;
            for _ in 0..60 {
                let api = unsafe { &*api };
                let status = unsafe {
                    match rng.pick(12) {
                        0 => (api.setup_experiment)(c, 0, 0.0, 0.0, rng.pick(2) as i32, 100.0),
                        1 => (api.enter_initialization_mode)(c),
                        2 => (api.exit_initialization_mode)(c),
                        3 => {
                            let h = [0.1, 0.5, -1.0, 0.0, f64::NAN][rng.pick(5) as usize];
                            let r = (api.do_step)(c, t, h, 0);
                            if r == 0 {
                                t += h;
                            }
                            r
                        }
                        4 => (api.do_step)(c, t + 7.0, 0.1, 0),
                        5 => {
                            let vr = [reals[rng.pick(reals.len() as u64) as usize]];
                            let v = [
                                [1.0, -1e30, f64::NAN, f64::INFINITY, 0.5][rng.pick(5) as usize]
                            ];
                            (api.set_real)(c, vr.as_ptr(), 1, v.as_ptr())
                        }
                        6 => {
                            let vr = [reals[rng.pick(reals.len() as u64) as usize], 1_000_000];
                            let mut v = [0.0; 2];
                            (api.get_real)(c, vr.as_ptr(), rng.pick(3) as usize, v.as_mut_ptr())
                        }
                        7 => (api.terminate)(c),
                        8 => {
                            t = 0.0;
                            (api.reset)(c)
                        }
                        9 => (api.get_real)(c, std::ptr::null(), 3, std::ptr::null_mut()),
                        10 => {
                            let mut s: *mut std::ffi::c_void = std::ptr::null_mut();
                            let r = (api.get_fmu_state)(c, &mut s);
                            if r == 0 {
                                (api.set_fmu_state)(c, s);
                                (api.free_fmu_state)(c, &mut s);
                            }
                            r
                        }
                        _ => (api.cancel_step)(c),
                    }
                };
                assert!(
                    (0..=4).contains(&status),
                    "{id} round {round}: status {status}"
                );
            }
            // Whatever happened, reset gives a working instance.
            i.reset()
                .unwrap_or_else(|e| panic!("{id} round {round}: {e}"));
            i.setup_experiment(0.0, None).unwrap();
            i.enter_initialization_mode().unwrap();
            i.exit_initialization_mode().unwrap();
            i.do_step(0.0, 0.5).unwrap();
        }
    }
}

/// Instantiate, initialize, step and free, many times over: run under
/// valgrind by the test command (memcheck: no invalid access, no
/// definite leak); here it checks that every cycle works.
#[test]
fn instantiate_free_cycles() {
    let cycles: u32 = std::env::var("DP_CYCLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    for (id, n) in [
        ("oscillator", cycles),
        ("dp_controller", cycles),
        ("dp_plant", cycles / 20 + 1),
    ] {
        let f = Fmu::load(fmu(id)).unwrap();
        for k in 0..n {
            let mut i = f.instantiate("cycle", k % 2 == 0).unwrap();
            i.setup_experiment(0.0, None).unwrap();
            i.enter_initialization_mode().unwrap();
            i.exit_initialization_mode().unwrap();
            i.do_step(0.0, 0.5).unwrap();
            let s = i.get_state().unwrap();
            let b = i.serialize_state(&s).unwrap();
            i.free_state(s).unwrap();
            let s = i.deserialize_state(&b).unwrap();
            i.set_state(&s).unwrap();
            i.free_state(s).unwrap();
            i.terminate().unwrap();
        }
    }
}
