//! The per-step hot path of the FMU allocates no memory once initialized, counted with a
//! counting global allocator on this test's thread: fmi2SetReal, fmi2DoStep,
//! fmi2GetReal/Boolean/Integer through the generic FMI layer (a moving centre of mass
//! included), and the exported fmi3SetFloat64, fmi3DoStep (with early return at valve edges)
//! and fmi3GetFloat64/Boolean/Int32 on arrays.

use std::alloc::{GlobalAlloc, Layout as AllocLayout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use tmf::fmi::ffi::into_handle;
use tmf::fmi::fmi3::{
    fmi3DoStep, fmi3EnterInitializationMode, fmi3ExitInitializationMode, fmi3FreeInstance,
    fmi3GetBoolean, fmi3GetFloat64, fmi3GetInt32, fmi3SetFloat64, fmi3SetInt64,
};
use tmf::fmi::instance::{Instance, LogSink, Logger, Model, Status};
use tmf::fmi::model::TmfModel;
use tmf::fmi::variables::Access;
use tmf::fmi::{ExportOptions, FmiVersion};
use tmf::Layout;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: AllocLayout) -> *mut u8 {
        if COUNTING.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: AllocLayout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: AllocLayout, new_size: usize) -> *mut u8 {
        if COUNTING.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_and_reading_outputs_allocates_nothing() {
    let model = TmfModel::new(&Layout::builtin("ref24").unwrap()).unwrap();
    let table = model.table().clone();
    let vr = |name: &str| table.by_name(name).unwrap().value_reference;
    let wrench_vrs: Vec<u32> = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"].map(vr).to_vec();
    let com_vrs: Vec<u32> = ["com_x", "com_y", "com_z"].map(vr).to_vec();
    let real_outputs: Vec<u32> = (1..=24)
        .flat_map(|i| {
            [
                format!("thruster[{i}].thrust"),
                format!("thruster[{i}].impulse"),
            ]
        })
        .map(|name| vr(&name))
        .chain(["fuel", "applied_Fx", "planned_Tz"].map(vr))
        .collect();
    let on_vrs: Vec<u32> = (1..=24).map(|i| vr(&format!("thruster[{i}].on"))).collect();
    let integer_vrs = ["n_on", "valve_openings", "status"].map(vr);

    let logger = Logger::new(LogSink::Memory(Vec::new()), "t", false);
    let mut fmu = Instance::new(model, logger, FmiVersion::Fmi2);
    assert_eq!(
        fmu.set_values(
            "fmi2SetInteger",
            &[vr("allocator")],
            &[1.0],
            Access::Int32,
            |v| v
        ),
        Status::Ok
    );
    assert_eq!(
        fmu.setup_experiment("fmi2SetupExperiment", 0.0, None),
        Status::Ok
    );
    assert_eq!(
        fmu.enter_initialization_mode("fmi2EnterInitializationMode", None),
        Status::Ok
    );
    assert_eq!(
        fmu.exit_initialization_mode("fmi2ExitInitializationMode"),
        Status::Ok
    );

    let mut reals = vec![0.0; real_outputs.len()];
    let mut booleans = vec![false; on_vrs.len()];
    let mut integers = [0i32; 3];
    let h = 3e-3;
    let mut run = |steps: usize, first: usize, fmu: &mut Instance<TmfModel>| {
        for k in first..first + steps {
            let sign = if (k / 100) % 2 == 0 { 1.0 } else { -1.0 };
            let wrench = [5.0 * sign, 3.0, -4.0, 1.0, -sign, 2.0];
            assert_eq!(
                fmu.set_values("fmi2SetReal", &wrench_vrs, &wrench, Access::Float64, |v| v),
                Status::Ok
            );
            // The centre of mass moves every 70 steps (taken at the next tick, pinv refreshes
            // B+ in place).
            let phase = (k / 70) as f64;
            let com = [0.02 * phase.sin(), -0.01 * phase.cos(), 0.005 * phase];
            assert_eq!(
                fmu.set_values("fmi2SetReal", &com_vrs, &com, Access::Float64, |v| v),
                Status::Ok
            );
            assert_eq!(fmu.do_step("fmi2DoStep", k as f64 * h, h).0, Status::Ok);
            fmu.get_values("fmi2GetReal", &real_outputs, &mut reals, |m, r, k| {
                m.get(r, k, Access::Float64)
            });
            fmu.get_values("fmi2GetBoolean", &on_vrs, &mut booleans, |m, r, k| {
                m.get(r, k, Access::Boolean).map(|v| v != 0.0)
            });
            fmu.get_values("fmi2GetInteger", &integer_vrs, &mut integers, |m, r, k| {
                m.get(r, k, Access::Int32).map(|v| v as i32)
            });
        }
    };
    run(300, 0, &mut fmu); // warm-up: three control intervals
    COUNTING.with(|c| c.set(true));
    run(1000, 300, &mut fmu);
    COUNTING.with(|c| c.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0);
    assert!(reals[48] > 0.0, "fuel: the run fired thrusters");
}

#[test]
fn fmi3_do_step_with_early_return_and_array_access_allocates_nothing() {
    let layout = Layout::builtin("ref24").unwrap();
    let model = TmfModel::of_version(&layout, FmiVersion::Fmi3, ExportOptions::default()).unwrap();
    let table = model.table().clone();
    let vr = |name: &str| table.by_name(name).unwrap().value_reference;
    let wrench_vrs: Vec<u32> = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"].map(vr).to_vec();
    let arrays = [vr("thrust"), vr("impulse"), vr("assigned"), vr("fuel")];
    let on = [vr("on")];
    let integers = [vr("n_on"), vr("valve_openings"), vr("status")];
    let logger = Logger::new(LogSink::Memory(Vec::new()), "t", false);
    let instance = Instance::new(model, logger, FmiVersion::Fmi3).with_fmi3_options(false, true);
    let c = into_handle(Box::new(instance));
    assert_eq!(
        fmi3SetInt64(c, [vr("allocator")].as_ptr(), 1, [1].as_ptr(), 1),
        0
    );
    assert_eq!(
        fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
        0
    );
    assert_eq!(fmi3ExitInitializationMode(c), 0);

    let mut reals = vec![0.0; 3 * 24 + 1];
    let mut booleans = vec![false; 24];
    let mut ints = [0i32; 3];
    let mut time = 0.0;
    let mut early_returns = 0;
    let mut run = |steps: usize, first: usize| {
        for k in first..first + steps {
            let sign = if (k / 10) % 2 == 0 { 1.0 } else { -1.0 };
            let wrench = [5.0 * sign, 3.0, -4.0, 1.0, -sign, 2.0];
            assert_eq!(
                fmi3SetFloat64(c, wrench_vrs.as_ptr(), 6, wrench.as_ptr(), 6),
                0
            );
            let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
            let h = 0.1;
            let status = fmi3DoStep(
                c,
                time,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            );
            assert_eq!(status, 0);
            early_returns += usize::from(early);
            time = last;
            let n = reals.len();
            assert_eq!(
                fmi3GetFloat64(c, arrays.as_ptr(), 4, reals.as_mut_ptr(), n),
                0
            );
            assert_eq!(
                fmi3GetBoolean(c, on.as_ptr(), 1, booleans.as_mut_ptr(), 24),
                0
            );
            assert_eq!(
                fmi3GetInt32(c, integers.as_ptr(), 3, ints.as_mut_ptr(), 3),
                0
            );
        }
    };
    run(30, 0); // warm-up
    COUNTING.with(|c| c.set(true));
    run(300, 30);
    COUNTING.with(|c| c.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0);
    assert!(
        early_returns > 50,
        "the run returned early at valve edges: {early_returns}"
    );
    assert!(reals[72] > 0.0, "fuel: the run fired thrusters");
    fmi3FreeInstance(c);
}
