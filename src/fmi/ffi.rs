//! What the two C ABIs ([`super::fmi2`], [`super::fmi3`]) share: the instance behind a C
//! handle, the panic barrier, and checked conversions of C pointers and arrays into slices and
//! strings. Every entry point of both ABIs
//! - rejects a null, foreign, freed or garbage instance handle: handles are looked up in the
//!   process-wide set of live instances before anything is dereferenced (a double
//!   FreeInstance, or a call after it, is an Error without touching freed memory), and the
//!   instance also carries a magic number,
//! - checks every pointer and array length before building a slice from it (an array must
//!   be aligned for its element type: a Rust slice cannot be built on a misaligned one, which
//!   C tolerates on x86; single values are read and written unaligned),
//! - runs its body inside `catch_unwind`, so no panic crosses the ABI: a panic becomes an Error
//!   status with a logged message and the instance goes to the Error phase.
//!
//! # Safety contract
//! The exports are called from C under the FMI calling rules: an instance handle comes from the
//! Instantiate function of its version and is used by one thread at a time, and every array
//! argument holds the stated number of elements. That contract, not the Rust signature, is
//! their precondition, which is why clippy's `not_unsafe_ptr_arg_deref` is allowed in the ABI
//! modules (the C signatures are fixed by the standard); each dereference is behind a
//! null/length check and a `SAFETY:` comment.

#![allow(clippy::not_unsafe_ptr_arg_deref)]

use super::instance::{Instance, Model, Phase, Status};
use super::model::TmfModel;
use super::variables::Access;
use std::collections::BTreeSet;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Mutex, MutexGuard};

/// Addresses of the instances handed out by Instantiate and not freed yet (both versions).
/// Looking a handle up here before dereferencing it makes a stale or garbage handle an Error
/// instead of a read of freed or unmapped memory. A lookup allocates nothing.
static LIVE_INSTANCES: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

/// The live-instance set; a panic while it was held cannot leave it inconsistent (every
/// operation is one insert, remove or lookup), so a poisoned lock is used as it is.
fn live_instances() -> MutexGuard<'static, BTreeSet<usize>> {
    LIVE_INSTANCES
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The instance type behind both ABIs.
pub type TmfInstance = Instance<TmfModel>;

/// The Error status code of both versions.
pub const ERROR: c_int = Status::Error as c_int;

/// Runs `body` on the instance behind `handle`, converting a caught panic into an Error.
pub fn with_instance(
    handle: *mut c_void,
    function: &'static str,
    body: impl FnOnce(&mut TmfInstance) -> Status,
) -> c_int {
    let Some(instance) = instance_ref(handle) else {
        return ERROR;
    };
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(status) => status.code(),
        Err(payload) => instance
            .panicked(function, &panic_message(&*payload))
            .code(),
    }
}

/// The live instance behind `handle`, or `None` for a null, foreign, freed or garbage pointer.
pub fn instance_ref<'a>(handle: *mut c_void) -> Option<&'a mut TmfInstance> {
    if handle.is_null() || !live_instances().contains(&(handle as usize)) {
        return None;
    }
    // SAFETY: `handle` is in LIVE_INSTANCES, so it is a pointer returned by fmi2Instantiate /
    // fmi3InstantiateCoSimulation (a leaked `Box<TmfInstance>`) that has not been passed to
    // FreeInstance; the importer never calls into one instance from two threads at once, so
    // this exclusive borrow is the only one.
    let instance = unsafe { &mut *(handle as *mut TmfInstance) };
    instance.is_valid().then_some(instance)
}

/// A new instance as the handle the importer holds (registered as live).
pub fn into_handle(instance: Box<TmfInstance>) -> *mut c_void {
    let handle = Box::into_raw(instance) as *mut c_void;
    live_instances().insert(handle as usize);
    handle
}

/// FreeInstance: drops the instance behind `handle` (with every FMU state it still holds); a
/// handle that is not live (null, already freed, foreign) is left alone.
pub fn free_instance(handle: *mut c_void) {
    let Some(instance) = instance_ref(handle) else {
        return;
    };
    if !live_instances().remove(&(handle as usize)) {
        return;
    }
    instance.invalidate();
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `handle` is the live `Box<TmfInstance>` leaked by Instantiate (checked by
        // instance_ref); ownership returns here exactly once, the magic is cleared above.
        drop(unsafe { Box::from_raw(handle as *mut TmfInstance) });
    }));
}

/// Runs an Instantiate function body, turning a panic into "no instance".
pub fn instantiate_guarded(body: impl FnOnce() -> Option<Box<TmfInstance>>) -> *mut c_void {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Some(instance)) => into_handle(instance),
        _ => std::ptr::null_mut(),
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        format!("panic: {text}")
    } else if let Some(text) = payload.downcast_ref::<String>() {
        format!("panic: {text}")
    } else {
        "panic".into()
    }
}

/// `ptr[..len]` as a slice; `Err` names the null pointer or the impossible length.
///
/// # Safety
/// When non-null, `ptr` must point to `len` initialized values that stay valid and unaliased
/// for `'a` (the FMI caller's guarantee for the arrays it passes).
pub unsafe fn slice<'a, T>(ptr: *const T, len: usize, what: &str) -> Result<&'a [T], String> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(format!("{what} is NULL"));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(format!("array length {len} of {what} is impossible"));
    }
    if !ptr.is_aligned() {
        return Err(misaligned::<T>(ptr as usize, what));
    }
    // SAFETY: non-null, aligned, length checked against isize::MAX bytes, validity per the
    // contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// Mutable counterpart of [`slice()`].
///
/// # Safety
/// As for [`slice()`], and the memory must be writable.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize, what: &str) -> Result<&'a mut [T], String> {
    if len == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(format!("{what} is NULL"));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(format!("array length {len} of {what} is impossible"));
    }
    if !ptr.is_aligned() {
        return Err(misaligned::<T>(ptr as usize, what));
    }
    // SAFETY: non-null, aligned, length checked against isize::MAX bytes, validity per the
    // contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
}

/// The error for an array at `address` that is not aligned for `T`.
fn misaligned<T>(address: usize, what: &str) -> String {
    format!(
        "{what} at address {address:#x} is not aligned to the {} bytes of its element type",
        std::mem::align_of::<T>()
    )
}

/// A C string argument as UTF-8 text.
///
/// # Safety
/// When non-null, `text` must point to a NUL-terminated string valid for `'a`.
pub unsafe fn text<'a>(text: *const c_char, what: &str) -> Result<&'a str, String> {
    if text.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-null and NUL-terminated per the contract.
    let c_text = unsafe { CStr::from_ptr(text) };
    c_text
        .to_str()
        .map_err(|_| format!("{what} is not valid UTF-8"))
}

/// The `vr[]` array and the `value[]` array of `n_values` elements of a get call as slices,
/// or an Error.
///
/// # Safety
/// `vr` must be NULL or an array of `nvr` elements, `value` NULL or a writable array of
/// `n_values` elements (the FMI caller's guarantee).
pub unsafe fn get_arrays<'a, T>(
    instance: &mut TmfInstance,
    function: &str,
    vr: *const u32,
    nvr: usize,
    value: *mut T,
    n_values: usize,
) -> Result<(&'a [u32], &'a mut [T]), Status> {
    // SAFETY: forwarded contract of this function.
    let arrays = unsafe {
        (
            slice(vr, nvr, "vr[]"),
            slice_mut(value, n_values, "value[]"),
        )
    };
    match arrays {
        (Ok(vrs), Ok(values)) => Ok((vrs, values)),
        (Err(message), _) | (_, Err(message)) => Err(instance.error(function, &message)),
    }
}

/// The `vr[]` and `value[]` arrays of a set call as slices, or an Error.
///
/// # Safety
/// `vr` must be NULL or an array of `nvr` elements, `value` NULL or an array of `n_values`
/// elements (the FMI caller's guarantee).
pub unsafe fn set_arrays<'a, T>(
    instance: &mut TmfInstance,
    function: &str,
    vr: *const u32,
    nvr: usize,
    value: *const T,
    n_values: usize,
) -> Result<(&'a [u32], &'a [T]), Status> {
    // SAFETY: forwarded contract of this function.
    let arrays = unsafe { (slice(vr, nvr, "vr[]"), slice(value, n_values, "value[]")) };
    match arrays {
        (Ok(vrs), Ok(values)) => Ok((vrs, values)),
        (Err(message), _) | (_, Err(message)) => Err(instance.error(function, &message)),
    }
}

/// Writes `value` through the out pointer `out`, or reports it as NULL.
///
/// # Safety
/// When non-null, `out` must be valid for a write of `T`.
pub unsafe fn write_out<T>(
    instance: &mut TmfInstance,
    function: &str,
    out: *mut T,
    what: &str,
    value: T,
) -> Status {
    if out.is_null() {
        return instance.error(function, &format!("{what} is NULL"));
    }
    // SAFETY: non-null and writable per the contract (unaligned: C may pass any address).
    unsafe { out.write_unaligned(value) };
    Status::Ok
}

/// A Get call of family `access`: `n_values` values converted to `T` by `convert` (FMI 2
/// passes `n_values = nvr`).
#[allow(clippy::too_many_arguments)]
pub fn get_call<T>(
    handle: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    access: Access,
    convert: fn(f64) -> T,
) -> c_int {
    with_instance(handle, function, |i| {
        // SAFETY: the FMI caller's guarantee: vr holds nvr and values n_values elements.
        match unsafe { get_arrays(i, function, vr, nvr, values, n_values) } {
            Ok((vrs, out)) => i.get_values(function, vrs, out, |m, r, k| {
                m.get(r, k, access).map(convert)
            }),
            Err(status) => status,
        }
    })
}

/// A Set call of family `access`: `n_values` values converted from `T` by `convert`.
#[allow(clippy::too_many_arguments)]
pub fn set_call<T: Copy>(
    handle: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *const T,
    n_values: usize,
    access: Access,
    convert: fn(T) -> f64,
) -> c_int {
    with_instance(handle, function, |i| {
        // SAFETY: the FMI caller's guarantee: vr holds nvr and values n_values elements.
        match unsafe { set_arrays(i, function, vr, nvr, values, n_values) } {
            Ok((vrs, input)) => i.set_values(function, vrs, input, access, convert),
            Err(status) => status,
        }
    })
}

/// GetFMUState: saves into the live state at `*target` or a new one, stored at `*target`.
///
/// # Safety
/// `target` must be NULL or a readable and writable state handle.
pub unsafe fn get_state(i: &mut TmfInstance, function: &str, target: *mut *mut c_void) -> Status {
    if target.is_null() {
        return i.error(function, "FMUstate is NULL");
    }
    // SAFETY: non-null and readable per the contract.
    let reuse = unsafe { target.read_unaligned() } as usize;
    match i.save_state(function, reuse) {
        Ok(handle) => {
            // SAFETY: non-null and writable per the contract.
            unsafe { target.write_unaligned(handle as *mut c_void) };
            Status::Ok
        }
        Err(status) => status,
    }
}

/// FreeFMUState of the state at `*target` (allowed in `allowed`), clearing the handle.
///
/// # Safety
/// `target` must be NULL or a readable and writable state handle.
pub unsafe fn free_state(
    i: &mut TmfInstance,
    function: &str,
    allowed: Phase,
    target: *mut *mut c_void,
) -> Status {
    if let Err(status) = i.check_phase(function, allowed) {
        return status;
    }
    if target.is_null() {
        return i.error(function, "FMUstate is NULL");
    }
    // SAFETY: non-null and readable per the contract.
    let handle = unsafe { target.read_unaligned() } as usize;
    let status = i.free_state(function, handle);
    if status == Status::Ok {
        // SAFETY: non-null and writable per the contract; the importer's handle is cleared.
        unsafe { target.write_unaligned(std::ptr::null_mut()) };
    }
    status
}

/// Serializes the state `handle` into the importer's buffer of `size` bytes , padding a larger buffer with NULs.
///
/// # Safety
/// `buffer` must be NULL or `size` writable bytes.
pub unsafe fn serialize_into(
    i: &mut TmfInstance,
    function: &str,
    handle: usize,
    buffer: *mut u8,
    size: usize,
) -> Status {
    let bytes = match i.serialize_state(function, handle) {
        Ok(bytes) => bytes,
        Err(status) => return status,
    };
    if size < bytes.len() {
        let message = format!(
            "size = {size} is too small: the state needs {} bytes (SerializedFMUStateSize)",
            bytes.len()
        );
        return i.error(function, &message);
    }
    // SAFETY: forwarded contract of this function.
    match unsafe { slice_mut(buffer, size, "serializedState") } {
        Ok(out) => {
            out[..bytes.len()].copy_from_slice(&bytes);
            out[bytes.len()..].fill(0);
            Status::Ok
        }
        Err(message) => i.error(function, &message),
    }
}

/// Deserializes `size` bytes into the state at `*target` (reused if live).
///
/// # Safety
/// `bytes` must be NULL or `size` readable bytes, `target` NULL or a readable and writable
/// state handle.
pub unsafe fn deserialize_from(
    i: &mut TmfInstance,
    function: &str,
    bytes: *const u8,
    size: usize,
    target: *mut *mut c_void,
) -> Status {
    if target.is_null() {
        return i.error(function, "FMUstate is NULL");
    }
    // SAFETY: forwarded contract of this function.
    let bytes = match unsafe { slice(bytes, size, "serializedState") } {
        Ok(bytes) => bytes,
        Err(message) => return i.error(function, &message),
    };
    // SerializeFMUState pads a larger buffer with NULs.
    let end = bytes.iter().rposition(|&b| b != 0).map_or(0, |p| p + 1);
    // SAFETY: `target` is non-null and readable per the contract.
    let reuse = unsafe { target.read_unaligned() } as usize;
    match i.deserialize_state(function, &bytes[..end], reuse) {
        Ok(handle) => {
            // SAFETY: `target` is non-null and writable per the contract.
            unsafe { target.write_unaligned(handle as *mut c_void) };
            Status::Ok
        }
        Err(status) => status,
    }
}
