//! The per-step hot path of the FMU (fmi2SetReal, fmi2DoStep, fmi2GetReal/Boolean/Integer
//! through the generic FMI layer), a moving centre of mass included, allocates no memory once
//! initialized, counted with a counting global allocator on this test's thread.

use std::alloc::{GlobalAlloc, Layout as AllocLayout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use tmf::fmi::instance::{Instance, LogSink, Logger, Model, Status};
use tmf::fmi::model::TmfModel;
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

    let mut fmu = Instance::new(model, Logger::new(LogSink::Memory(Vec::new()), "t", false));
    assert_eq!(
        fmu.set_values(
            "fmi2SetInteger",
            &[vr("allocator")],
            &[1],
            TmfModel::set_integer
        ),
        Status::Ok
    );
    assert_eq!(fmu.setup_experiment(0.0), Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Status::Ok);
    assert_eq!(fmu.exit_initialization_mode(), Status::Ok);

    let mut reals = vec![0.0; real_outputs.len()];
    let mut booleans = vec![false; on_vrs.len()];
    let mut integers = [0i32; 3];
    let h = 3e-3;
    let mut run = |steps: usize, first: usize, fmu: &mut Instance<TmfModel>| {
        for k in first..first + steps {
            let sign = if (k / 100) % 2 == 0 { 1.0 } else { -1.0 };
            let wrench = [5.0 * sign, 3.0, -4.0, 1.0, -sign, 2.0];
            assert_eq!(
                fmu.set_values("fmi2SetReal", &wrench_vrs, &wrench, TmfModel::set_real),
                Status::Ok
            );
            // The centre of mass moves every 70 steps (taken at the next tick, pinv refreshes
            // B+ in place).
            let phase = (k / 70) as f64;
            let com = [0.02 * phase.sin(), -0.01 * phase.cos(), 0.005 * phase];
            assert_eq!(
                fmu.set_values("fmi2SetReal", &com_vrs, &com, TmfModel::set_real),
                Status::Ok
            );
            assert_eq!(fmu.do_step(k as f64 * h, h), Status::Ok);
            fmu.get_values("fmi2GetReal", &real_outputs, &mut reals, TmfModel::get_real);
            fmu.get_values(
                "fmi2GetBoolean",
                &on_vrs,
                &mut booleans,
                TmfModel::get_boolean,
            );
            fmu.get_values(
                "fmi2GetInteger",
                &integer_vrs,
                &mut integers,
                TmfModel::get_integer,
            );
        }
    };
    run(300, 0, &mut fmu); // warm-up: three control intervals
    COUNTING.with(|c| c.set(true));
    run(1000, 300, &mut fmu);
    COUNTING.with(|c| c.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0);
    assert!(reals[48] > 0.0, "fuel: the run fired thrusters");
}
