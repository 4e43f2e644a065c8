//! The export layer through the C ABI of the packaged oscillator FMU (and
//! the two project FMUs where the property is theirs too): state machine,
//! panics, FMU state, threads, parameter validation, logging, time.

use dp_tests::fmu;
use fmi2_import::{Fmu, Instance};
use std::ffi::CString;

fn vr(f: &Fmu, name: &str) -> u32 {
    f.md.variable(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn ready(f: &Fmu, name: &str) -> Instance {
    let mut i = f.instantiate(name, true).unwrap();
    i.setup_experiment(0.0, Some(100.0)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

#[test]
fn illegal_call_sequences_give_error_and_a_log_line() {
    let f = Fmu::load(fmu("oscillator")).unwrap();
    // DoStep before initialization.
    let mut i = f.instantiate("a", false).unwrap();
    let e = i.do_step(0.0, 0.1).unwrap_err();
    assert!(e.is(fmi2_sys::Status::Error), "{e}");
    dp_tests::assert_logged(&e, &["illegal call fmi2DoStep in state Instantiated"]);
    // The instance is now in the error state and refuses to step even after a legal sequence.
    assert!(i.enter_initialization_mode().is_err());
    // fmi2Reset brings it back.
    i.reset().unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.1).unwrap();

    // Get before EnterInitializationMode.
    let mut j = f.instantiate("b", false).unwrap();
    let mut x = [0.0];
    let e = j.get_real(&[vr(&f, "x")], &mut x).unwrap_err();
    dp_tests::assert_logged(&e, &["illegal call fmi2Get* in state Instantiated"]);

    // Setting an output, setting a fixed parameter after initialization.
    let mut k = ready(&f, "c");
    let e = k.set_real(&[vr(&f, "x")], &[1.0]).unwrap_err();
    dp_tests::assert_logged(&e, &["cannot set x", "computed by the model"]);
    let mut k = ready(&f, "d");
    let e = k.set_real(&[vr(&f, "k")], &[2.0]).unwrap_err();
    dp_tests::assert_logged(&e, &["cannot set k", "fixed"]);
    // A tunable parameter may be set between steps.
    let mut k = ready(&f, "e");
    k.set_real(&[vr(&f, "c")], &[0.5]).unwrap();
    // A wrong type and an unknown value reference.
    let e = k.get_real(&[vr(&f, "steps")], &mut x).unwrap_err();
    dp_tests::assert_logged(&e, &["is the Integer variable steps, not a Real"]);
    let mut k = ready(&f, "g");
    let e = k.get_real(&[9999], &mut x).unwrap_err();
    dp_tests::assert_logged(&e, &["value reference 9999 does not exist"]);
    // Terminate twice.
    let mut k = ready(&f, "h");
    k.terminate().unwrap();
    let e = k.terminate().unwrap_err();
    dp_tests::assert_logged(&e, &["illegal call fmi2Terminate in state Terminated"]);
    // NULL component: fmi2Error, no crash.
    let r = unsafe { (k.api().do_step)(std::ptr::null_mut(), 0.0, 0.1, 0) };
    assert_eq!(r, 3);
}

#[test]
fn time_is_checked_against_the_communication_points() {
    let f = Fmu::load(fmu("oscillator")).unwrap();
    let mut i = ready(&f, "t");
    i.do_step(0.0, 0.1).unwrap();
    // A communication point that does not continue where the last step ended.
    let e = i.do_step(0.3, 0.1).unwrap_err();
    dp_tests::assert_logged(
        &e,
        &["currentCommunicationPoint = 0.3 but the last step ended at 0.1"],
    );
    // Step size zero / negative.
    let mut i = ready(&f, "t2");
    let e = i.do_step(0.0, 0.0).unwrap_err();
    dp_tests::assert_logged(&e, &["communicationStepSize = 0"]);
    // Past the stop time (100 s).
    let mut i = ready(&f, "t3");
    let e = i.do_step(0.0, 100.5).unwrap_err();
    dp_tests::assert_logged(&e, &["would pass the stop time 100"]);
    // Accumulated float error in the importer's time is tolerated, and
    // internal time stays start + n·h: after 10⁴ steps of 0.01 it is exact.
    let mut i = ready(&f, "t4");
    let mut t_importer = 0.0f64;
    for _ in 0..10_000 {
        i.do_step(t_importer, 0.01).unwrap();
        t_importer += 0.01;
    }
    assert!(
        (t_importer - 100.0).abs() > 1e-12,
        "the importer's sum should have drifted for this test to mean anything"
    );
    assert_eq!(i.last_successful_time().unwrap(), 100.0);
}

#[test]
fn a_panic_inside_the_model_becomes_fatal_and_the_host_survives() {
    let f = Fmu::load(fmu("oscillator")).unwrap();
    let mut i = f.instantiate("p", true).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.set_real(&[vr(&f, "test.panic_time")], &[0.25]).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.1).unwrap();
    i.do_step(0.1, 0.1).unwrap();
    let e = i.do_step(0.2, 0.1).unwrap_err();
    assert!(e.is(fmi2_sys::Status::Fatal), "{e}");
    dp_tests::assert_logged(
        &e,
        &["panic inside fmi2DoStep", "test.panic_time = 0.25 reached"],
    );
    // Every later call refuses with fatal; the process is still here.
    let e = i.do_step(0.3, 0.1).unwrap_err();
    assert!(e.is(fmi2_sys::Status::Fatal), "{e}");
    assert!(i.reset().is_err());
    // Other instances of the same binary are unaffected.
    let mut j = ready(&f, "q");
    j.do_step(0.0, 0.5).unwrap();
}

#[test]
fn fmu_state_round_trips_bit_exactly() {
    for (id, dt, outputs) in [
        ("oscillator", 0.1, vec!["x", "v", "energy"]),
        (
            "dp_plant",
            0.5,
            vec![
                "ship.north",
                "ship.east",
                "ship.heading",
                "sensor.pos_x",
                "power.total",
                "load.drift_y",
            ],
        ),
        ("dp_controller", 0.5, vec!["cmd.pd_bow_1", "demand.fy"]),
        // The observer, the reference filter, the checks and the
        // allocation's memory (the previous thrust of the rate limits).
        (
            "dp_controller_modern",
            0.5,
            vec![
                "cmd.pd_bow_1",
                "demand.fy",
                "est.east",
                "bias.east",
                "thrust_req.prop_1",
            ],
        ),
    ] {
        let f = Fmu::load(fmu(id)).unwrap();
        let vrs: Vec<u32> = outputs.iter().map(|n| vr(&f, n)).collect();
        let mut i = ready(&f, "s");
        // For the controller, give it an error to work on.
        if id.starts_with("dp_controller") {
            i.set_real(&[vr(&f, "sensor.pos_y")], &[2.0]).unwrap();
        }
        let mut t = 0.0;
        for _ in 0..20 {
            i.do_step(t, dt).unwrap();
            t += dt;
        }
        let saved = i.get_state().unwrap();
        let bytes = i.serialize_state(&saved).unwrap();
        let t_saved = t;
        let run = |i: &mut Instance, mut t: f64| {
            let mut out = Vec::new();
            for _ in 0..20 {
                i.do_step(t, dt).unwrap();
                t += dt;
                let mut v = vec![0.0; vrs.len()];
                i.get_real(&vrs, &mut v).unwrap();
                out.push(v);
            }
            out
        };
        let first = run(&mut i, t_saved);
        i.set_state(&saved).unwrap();
        let second = run(&mut i, t_saved);
        assert_eq!(bits(&first), bits(&second), "{id}: restore and step again");
        // Deserialized into a fresh instance: the same bits again.
        let mut j = ready(&f, "s2");
        let restored = j.deserialize_state(&bytes).unwrap();
        j.set_state(&restored).unwrap();
        let third = run(&mut j, t_saved);
        assert_eq!(
            bits(&first),
            bits(&third),
            "{id}: serialize, deserialize elsewhere, step"
        );
        // The steps after the save changed something (the test is not vacuous).
        assert_ne!(
            bits(&first[..1]),
            bits(&first[19..]),
            "{id}: outputs did not change"
        );
        i.free_state(saved).unwrap();
        j.free_state(restored).unwrap();
        // Garbage bytes are refused with a message.
        let e = j
            .deserialize_state(&[1, 2, 3])
            .err()
            .expect("garbage must be refused");
        dp_tests::assert_logged(&e, &["not a serialized state"]);
    }
}

fn bits(v: &[Vec<f64>]) -> Vec<Vec<u64>> {
    v.iter()
        .map(|r| r.iter().map(|x| x.to_bits()).collect())
        .collect()
}

#[test]
fn two_threads_stepping_two_instances_match_one_thread() {
    for (id, out) in [("oscillator", "x"), ("dp_plant", "ship.north")] {
        let f = std::sync::Arc::new(Fmu::load(fmu(id)).unwrap());
        let run = move |f: &Fmu, name: &str, seed_or_x0: f64| -> Vec<u64> {
            let mut i = f.instantiate(name, false).unwrap();
            i.setup_experiment(0.0, None).unwrap();
            if id == "oscillator" {
                i.set_real(&[vr(f, "x0")], &[seed_or_x0]).unwrap();
            } else {
                i.set_integer(&[vr(f, "seed")], &[seed_or_x0 as i32])
                    .unwrap();
            }
            i.enter_initialization_mode().unwrap();
            i.exit_initialization_mode().unwrap();
            let o = vr(f, out);
            let mut r = Vec::new();
            for k in 0..400 {
                i.do_step(k as f64 * 0.5, 0.5).unwrap();
                let mut v = [0.0];
                i.get_real(&[o], &mut v).unwrap();
                r.push(v[0].to_bits());
            }
            r
        };
        let a1 = run(&f, "a", 1.0);
        let b1 = run(&f, "b", 2.0);
        let (fa, fb) = (f.clone(), f.clone());
        let ta = std::thread::spawn(move || run(&fa, "a", 1.0));
        let tb = std::thread::spawn(move || run(&fb, "b", 2.0));
        let (a2, b2) = (ta.join().unwrap(), tb.join().unwrap());
        assert_eq!(a1, a2, "{id}");
        assert_eq!(b1, b2, "{id}");
        assert_ne!(
            a1, b1,
            "{id}: the two instances must differ for the test to mean anything"
        );
    }
}

#[test]
fn bad_parameter_values_are_refused_with_name_value_and_range() {
    let f = Fmu::load(fmu("dp_plant")).unwrap();
    let mut i = f.instantiate("v", false).unwrap();
    let e = i.set_real(&[vr(&f, "env.hs")], &[-1.0]).unwrap_err();
    dp_tests::assert_logged(&e, &["env.hs = -1 is outside the allowed range [0, 25] m"]);
    let mut i = f.instantiate("v2", false).unwrap();
    let e = i
        .set_real(&[vr(&f, "env.wind_speed")], &[f64::NAN])
        .unwrap_err();
    dp_tests::assert_logged(&e, &["env.wind_speed = NaN is not a finite number"]);
    let mut i = f.instantiate("v3", false).unwrap();
    let e = i
        .set_real(&[vr(&f, "env.current_speed")], &[f64::INFINITY])
        .unwrap_err();
    dp_tests::assert_logged(&e, &["env.current_speed = inf is not a finite number"]);
    // Cross-checks at the end of initialization: a sensor period that is not a multiple of the step.
    let mut i = f.instantiate("v4", false).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.set_real(&[vr(&f, "sensor.acoustic_period")], &[0.55])
        .unwrap();
    i.set_real(&[vr(&f, "sim.dt")], &[0.1]).unwrap();
    i.enter_initialization_mode().unwrap();
    let e = i.exit_initialization_mode().unwrap_err();
    dp_tests::assert_logged(
        &e,
        &["sensor.acoustic_period = 0.55 s must be a whole multiple of sim.dt = 0.1 s"],
    );
    // A missing data file names the file.
    let mut i = f.instantiate("v5", false).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.set_string(&[vr(&f, "vessel.data")], &["vessels/nosuch/vessel.toml"])
        .unwrap();
    i.enter_initialization_mode().unwrap();
    let e = i.exit_initialization_mode().unwrap_err();
    dp_tests::assert_logged(
        &e,
        &["vessels/nosuch/vessel.toml: cannot read the vessel data set"],
    );
}

#[test]
fn debug_logging_honours_categories() {
    let f = Fmu::load(fmu("oscillator")).unwrap();
    let mut i = f.instantiate("l", false).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.1).unwrap();
    assert!(
        i.take_log().iter().all(|r| r.category != "logCalls"),
        "logCalls must be off when logging is off"
    );
    // loggingOn for all categories: everything but the per-call log.
    i.set_debug_logging(true, &[]).unwrap();
    i.do_step(0.1, 0.1).unwrap();
    assert!(
        i.take_log().iter().all(|r| r.category != "logCalls"),
        "logCalls only when asked for by name"
    );
    i.set_debug_logging(true, &["logCalls"]).unwrap();
    i.do_step(0.2, 0.1).unwrap();
    let log = i.take_log();
    assert!(
        log.iter()
            .any(|r| r.category == "logCalls"
                && r.message.contains(
                    "fmi2DoStep(currentCommunicationPoint = 0.2, communicationStepSize = 0.1) in state StepComplete"
                )),
        "{log:?}"
    );
    i.set_debug_logging(false, &[]).unwrap();
    i.do_step(0.3, 0.1).unwrap();
    assert!(i.take_log().is_empty());
    // Warnings with logging off (loggingOn is for debug logging): the
    // controller's degraded timing reaches an importer's default run (on
    // the previous main only with debug logging on).
    let c = Fmu::load(fmu("dp_controller")).unwrap();
    let mut k = c.instantiate("w", false).unwrap();
    k.setup_experiment(0.0, None).unwrap();
    k.enter_initialization_mode().unwrap();
    k.exit_initialization_mode().unwrap();
    k.do_step(0.0, 4.0).unwrap();
    let log = k.take_log();
    assert!(
        log.iter()
            .any(|r| r.category == "logStatusWarning" && r.message.contains("timing is degraded")),
        "{log:?}"
    );
    // An undeclared category is an error that names the declared ones.
    let e = i.set_debug_logging(true, &["logNoSuch"]).unwrap_err();
    dp_tests::assert_logged(&e, &["unknown log category \"logNoSuch\"", "logEvents"]);
    // Errors are logged even with logging off.
    let mut j = f.instantiate("m", false).unwrap();
    let e = j.do_step(0.0, 0.1).unwrap_err();
    dp_tests::assert_logged(&e, &["illegal call fmi2DoStep"]);
}

#[test]
fn resource_locations_in_every_form_and_null() {
    let f = Fmu::load(fmu("dp_plant")).unwrap();
    let res = f.dir.join("resources");
    let abs = res.display().to_string();
    let forms = [
        format!("file://{abs}"),
        format!("file://{abs}/"),
        format!("file:{abs}"),
        format!("file://localhost{abs}"),
        url::Url::from_directory_path(&res).unwrap().to_string(),
    ];
    let guid = CString::new(f.md.guid.clone()).unwrap();
    let lib =
        unsafe { libloading::Library::new(f.dir.join("binaries/linux64/dp_plant.so")).unwrap() };
    type Inst = unsafe extern "C" fn(
        *const i8,
        i32,
        *const i8,
        *const i8,
        *const std::ffi::c_void,
        i32,
        i32,
    ) -> *mut std::ffi::c_void;
    type Free = unsafe extern "C" fn(*mut std::ffi::c_void);
    type Simple = unsafe extern "C" fn(*mut std::ffi::c_void) -> i32;
    type Setup = unsafe extern "C" fn(*mut std::ffi::c_void, i32, f64, f64, i32, f64) -> i32;
    let inst: libloading::Symbol<Inst> = unsafe { lib.get(b"fmi2Instantiate\0").unwrap() };
    let free: libloading::Symbol<Free> = unsafe { lib.get(b"fmi2FreeInstance\0").unwrap() };
    let enter: libloading::Symbol<Simple> =
        unsafe { lib.get(b"fmi2EnterInitializationMode\0").unwrap() };
    let exit: libloading::Symbol<Simple> =
        unsafe { lib.get(b"fmi2ExitInitializationMode\0").unwrap() };
    let setup: libloading::Symbol<Setup> = unsafe { lib.get(b"fmi2SetupExperiment\0").unwrap() };
    let name = CString::new("r").unwrap();
    for form in &forms {
        let loc = CString::new(form.as_str()).unwrap();
        unsafe {
            // NULL callbacks: logging must cope with no logger at all.
            let c = inst(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                loc.as_ptr(),
                std::ptr::null(),
                0,
                0,
            );
            assert!(!c.is_null(), "{form}");
            assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(enter(c), 0);
            assert_eq!(exit(c), 0, "{form}: the vessel data set must be found");
            free(c);
        }
    }
    // NULL resource location: instantiation works, initialization says why it cannot read the data.
    unsafe {
        let c = inst(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(enter(c), 0);
        assert_eq!(exit(c), 3);
        free(c);
        // Model exchange is refused; a wrong GUID is refused.
        let loc = CString::new(forms[0].as_str()).unwrap();
        assert!(inst(
            name.as_ptr(),
            0,
            guid.as_ptr(),
            loc.as_ptr(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
        let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        assert!(inst(
            name.as_ptr(),
            1,
            bad.as_ptr(),
            loc.as_ptr(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
    }
}

#[test]
fn strings_booleans_integers_through_the_abi() {
    let f = Fmu::load(fmu("oscillator")).unwrap();
    let mut i = f.instantiate("s", false).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.set_string(&[vr(&f, "label")], &["hello world"]).unwrap();
    i.set_integer(&[vr(&f, "substeps")], &[7]).unwrap();
    i.enter_initialization_mode().unwrap();
    // Outputs are available in initialization mode.
    assert_eq!(
        i.get_string(&[vr(&f, "label_out")]).unwrap(),
        vec!["hello world".to_string()]
    );
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.1).unwrap();
    let mut n = [0];
    i.get_integer(&[vr(&f, "steps")], &mut n).unwrap();
    assert_eq!(n[0], 1);
    i.set_boolean(&[vr(&f, "frozen")], &[true]).unwrap();
    let mut x1 = [0.0];
    i.get_real(&[vr(&f, "x")], &mut x1).unwrap();
    i.do_step(0.1, 0.1).unwrap();
    let mut x2 = [0.0];
    i.get_real(&[vr(&f, "x")], &mut x2).unwrap();
    assert_eq!(x1, x2, "frozen holds the state");
    let mut b = [false];
    i.get_boolean(&[vr(&f, "moving")], &mut b).unwrap();
    assert!(b[0]);
}

#[test]
fn oscillator_matches_the_analytic_solution() {
    // The layer's own model must be right too: free damped oscillation,
    // RK4 with 0.01 s sub-steps, against the closed form (error ~1e-10).
    let f = Fmu::load(fmu("oscillator")).unwrap();
    let mut i = ready(&f, "o");
    let (m, k, c) = (1.0f64, 1.0f64, 0.1f64);
    let wn = (k / m).sqrt();
    let z = c / (2.0 * (k * m).sqrt());
    let wd = wn * (1.0 - z * z).sqrt();
    let x = vr(&f, "x");
    for n in 0..1000 {
        i.do_step(n as f64 * 0.01, 0.01).unwrap();
    }
    let t = 10.0;
    let exact = (-z * wn * t).exp() * ((wd * t).cos() + z * wn / wd * (wd * t).sin());
    let mut v = [0.0];
    i.get_real(&[x], &mut v).unwrap();
    assert!((v[0] - exact).abs() < 1e-8, "x(10) = {} vs {exact}", v[0]);
}

/// Issue 11 item 5: a state restored into an instance with other fixed
/// parameters (or into one never initialized, as in a fresh process)
/// continues exactly as the instance it was taken from: the state carries
/// the parameters and the model re-derives what it computed from them.
#[test]
fn restored_state_uses_the_parameters_it_carries() {
    let f = Fmu::load(fmu("dp_plant")).unwrap();
    let outs: Vec<u32> = ["sensor.pos_x", "sensor.pos_y", "ship.north", "ship.east"]
        .iter()
        .map(|n| vr(&f, n))
        .collect();
    let (noise, dt) = (vr(&f, "sensor.acoustic_noise"), vr(&f, "sim.dt"));
    let dt_out = 0.5;
    let run = |i: &mut Instance, mut t: f64| {
        let mut out = Vec::new();
        for _ in 0..40 {
            i.do_step(t, dt_out).unwrap();
            t += dt_out;
            let mut v = vec![0.0; outs.len()];
            i.get_real(&outs, &mut v).unwrap();
            out.push(v);
        }
        out
    };
    let mut a = ready(&f, "a");
    let mut t = 0.0;
    for _ in 0..20 {
        a.do_step(t, dt_out).unwrap();
        t += dt_out;
    }
    let saved = a.get_state().unwrap();
    let bytes = a.serialize_state(&saved).unwrap();
    let first = run(&mut a, t);
    // Another instance with other fixed parameters.
    let mut b = f.instantiate("b", true).unwrap();
    b.setup_experiment(0.0, Some(100.0)).unwrap();
    b.set_real(&[noise, dt], &[3.0, 0.05]).unwrap();
    b.enter_initialization_mode().unwrap();
    b.exit_initialization_mode().unwrap();
    let own = run(&mut b, 0.0);
    let restored = b.deserialize_state(&bytes).unwrap();
    b.set_state(&restored).unwrap();
    let mut back = [0.0; 2];
    b.get_real(&[noise, dt], &mut back).unwrap();
    assert_eq!(
        back,
        [0.3, 0.1],
        "the restored parameters are the saved ones"
    );
    let second = run(&mut b, t);
    assert_eq!(
        bits(&first),
        bits(&second),
        "other parameters before the restore"
    );
    assert_ne!(
        bits(&own[..5]),
        bits(&first[..5]),
        "the parameters matter (test not vacuous)"
    );
    // An instance that was only instantiated (a fresh process).
    let mut c = f.instantiate("c", true).unwrap();
    let restored_c = c.deserialize_state(&bytes).unwrap();
    c.set_state(&restored_c).unwrap();
    let third = run(&mut c, t);
    assert_eq!(bits(&first), bits(&third), "restored into a fresh instance");
    for (i, s) in [(&mut a, saved), (&mut b, restored), (&mut c, restored_c)] {
        i.free_state(s).unwrap();
    }
}

/// A serialized state with a valid header but the wrong number of values
/// is refused at deserialization (fmi2Error), never accepted to fail later.
#[test]
fn structurally_invalid_serialized_state_is_refused() {
    let f = Fmu::load(fmu("oscillator")).unwrap();
    let mut i = ready(&f, "s");
    i.do_step(0.0, 0.1).unwrap();
    let s = i.get_state().unwrap();
    let bytes = i.serialize_state(&s).unwrap();
    // postcard: the header (magic [u8; 8], format varint, model and GUID as
    // varint length + text), then the snapshot: mode (varint), then the
    // numeric values' length (varint) and data (8 bytes each).
    let n = f.md.variables.len();
    assert!(n < 128, "one-byte varint");
    let model = &bytes[10..10 + bytes[9] as usize];
    assert_eq!(&bytes[..8], b"FMI2XST\0", "layout as assumed");
    assert_eq!(model, b"oscillator", "layout as assumed");
    let g = 10 + bytes[9] as usize;
    let off = g + 1 + bytes[g] as usize + 1;
    assert_eq!(bytes[off] as usize, n, "layout as assumed");
    let mut bad = bytes[..off].to_vec();
    bad.push(n as u8 - 1);
    bad.extend_from_slice(&bytes[off + 9..]);
    let e = i
        .deserialize_state(&bad)
        .err()
        .expect("a state with one value too few must be refused");
    dp_tests::assert_logged(&e, &["cannot be used", "variables"]);
    i.free_state(s).unwrap();
}

/// The serialized state is versioned: a state of another format version,
/// or of the previous format (bincode 1), is refused with the version it
/// has and the one the FMU reads; one of another model is refused by name.
#[test]
fn a_serialized_state_of_another_version_is_refused_by_name() {
    let f = Fmu::load(fmu("oscillator")).unwrap();
    let mut i = ready(&f, "v");
    i.do_step(0.0, 0.1).unwrap();
    let s = i.get_state().unwrap();
    let bytes = i.serialize_state(&s).unwrap();
    assert_eq!(
        bytes[8],
        fmi2_export::STATE_FORMAT as u8,
        "the format follows the magic"
    );
    // The same state claiming format 3.
    let mut v3 = bytes.clone();
    v3[8] = 3;
    let e = i.deserialize_state(&v3).err().expect("format 3 refused");
    dp_tests::assert_logged(&e, &["format version 3", "reads format version 2"]);
    // The first bytes of a format-1 state (bincode 1: the length of the
    // magic text as u64, then the text).
    let mut v1 = 20u64.to_le_bytes().to_vec();
    v1.extend_from_slice(b"fmi2-export state v1");
    v1.extend_from_slice(&[0; 32]);
    let e = i.deserialize_state(&v1).err().expect("format 1 refused");
    dp_tests::assert_logged(&e, &["format version 1", "do not carry across versions"]);
    // A plant state given to the oscillator.
    let p = Fmu::load(fmu("dp_plant")).unwrap();
    let mut pi = ready(&p, "p");
    let ps = pi.get_state().unwrap();
    let pb = pi.serialize_state(&ps).unwrap();
    let e = i
        .deserialize_state(&pb)
        .err()
        .expect("another model refused");
    dp_tests::assert_logged(&e, &["another model", "dp_plant"]);
    i.free_state(s).unwrap();
    pi.free_state(ps).unwrap();
}

/// Issue 13 item 2: the sea's wave tables are derived data, rebuilt on
/// restore, not carried by the saved state: the plant's serialized state is
/// smaller than its wave tables alone (400 components × the RAO direction
/// grid × 9 numbers), and it restores bit for bit (the serialization tests
/// above).
#[test]
fn the_plants_serialized_state_carries_no_wave_tables() {
    let f = Fmu::load(fmu("dp_plant")).unwrap();
    let mut i = ready(&f, "p");
    i.do_step(0.0, 0.5).unwrap();
    let s = i.get_state().unwrap();
    let bytes = i.serialize_state(&s).unwrap();
    let v = dp_tests::vessel();
    let tables = 400 * v.motion_rao.mu_deg.len() * 9 * 8;
    println!(
        "serialized plant state: {} bytes; wave tables alone: {tables} bytes",
        bytes.len()
    );
    assert!(bytes.len() < tables, "{} bytes", bytes.len());
    i.free_state(s).unwrap();
}

/// The index of a variable in the model description (= its value
/// reference in these FMUs, and its place in a snapshot's values).
fn vr_of(f: &Fmu, name: &str) -> u32 {
    f.md.variables.iter().find(|v| v.name == name).unwrap().vr
}

/// A serialized state with `value` in place of variable `vr`'s value
/// (postcard layout, as `structurally_invalid_serialized_state_is_refused`
/// reads it: header, mode, the values' count, then 8 bytes each).
fn with_value(f: &Fmu, bytes: &[u8], vr: u32, value: f64) -> Vec<u8> {
    let g = 10 + bytes[9] as usize;
    let n = f.md.variables.len();
    let off = g + 1 + bytes[g] as usize + 1;
    // The count is a one-byte varint below 128, two bytes above.
    let (count, first) = if n < 128 {
        (bytes[off] as usize, off + 1)
    } else {
        (
            (bytes[off] & 0x7f) as usize | ((bytes[off + 1] as usize) << 7),
            off + 2,
        )
    };
    assert_eq!(count, n, "layout as assumed");
    let at = first + 8 * vr as usize;
    let mut b = bytes.to_vec();
    b[at..at + 8].copy_from_slice(&value.to_le_bytes());
    b
}

/// A deserialized state is checked for its values, not only its shape:
/// a zero integration step (which hung the next step) and a NaN wave
/// height (which poisoned every output) are refused by name, as a set of
/// the same value is (on the previous main both were accepted).
#[test]
fn a_deserialized_state_is_checked_for_its_values() {
    let f = Fmu::load(fmu("dp_plant")).unwrap();
    let mut i = ready(&f, "p");
    i.do_step(0.0, 0.1).unwrap();
    let s = i.get_state().unwrap();
    let bytes = i.serialize_state(&s).unwrap();
    let good = i.deserialize_state(&bytes).unwrap();
    i.free_state(good).unwrap();
    for (name, x) in [("sim.dt", 0.0), ("env.hs", f64::NAN)] {
        let bad = with_value(&f, &bytes, vr_of(&f, name), x);
        let e = i
            .deserialize_state(&bad)
            .err()
            .unwrap_or_else(|| panic!("{name} = {x} accepted"));
        dp_tests::assert_logged(&e, &[name, "cannot be used"]);
        i.reset().unwrap();
        i = ready(&f, "p");
    }
    i.free_state(s).unwrap();
}

/// Time stays representable: a step at a time where t + h rounds to t is
/// refused (it would stand still), and the tolerance on communication
/// points stays a small share of the step at large times (on the previous
/// main it was 1e-9 of |t|: 10 s at t = 1e10 s, so a point 1 s off the
/// grid was accepted).
#[test]
fn time_stays_representable_and_its_tolerance_small() {
    let f = Fmu::load(fmu("oscillator")).unwrap();
    let mut i = f.instantiate("t", true).unwrap();
    i.setup_experiment(1e17, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    let e = i.do_step(1e17, 0.1).expect_err("t + h = t refused");
    dp_tests::assert_logged(&e, &["cannot be represented"]);
    let mut j = f.instantiate("u", true).unwrap();
    j.setup_experiment(1e10, None).unwrap();
    j.enter_initialization_mode().unwrap();
    j.exit_initialization_mode().unwrap();
    j.do_step(1e10, 0.1).unwrap();
    let e = j
        .do_step(1e10 + 1.1, 0.1)
        .expect_err("1 s off the grid refused");
    dp_tests::assert_logged(&e, &["currentCommunicationPoint"]);
}

/// A tunable set between steps meets the rules of initialization: the
/// controller's zone boundaries out of order are refused mid-run as at
/// the start (on the previous main they were accepted between samples).
#[test]
fn a_tunable_set_mid_run_meets_the_initialization_rules() {
    let f = Fmu::load(fmu("dp_controller")).unwrap();
    let mut i = ready(&f, "c");
    i.do_step(0.0, 0.5).unwrap();
    let (a, b) = (vr_of(&f, "zone.x_a"), vr_of(&f, "zone.x_b"));
    let mut now = [0.0; 2];
    i.get_real(&[a, b], &mut now).unwrap();
    let e = i
        .set_real(&[a], &[now[1] + 1.0])
        .expect_err("zone A outside zone B refused");
    dp_tests::assert_logged(&e, &["zone.x_a", "must not exceed zone.x_b"]);
    let mut after = [0.0; 2];
    let mut k = ready(&f, "d");
    k.do_step(0.0, 0.5).unwrap();
    k.set_real(&[a], &[now[1] - 1.0]).unwrap();
    k.get_real(&[a, b], &mut after).unwrap();
    assert_eq!(
        after,
        [now[1] - 1.0, now[1]],
        "a set within the rules is taken"
    );
}
