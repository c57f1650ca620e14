//! Links the system OpenBLAS, which provides the BLAS, CBLAS and LAPACK symbols that
//! `ndarray-linalg` (through `lax` and `lapack-sys`) and `ndarray`'s `blas` feature call.
//!
//! `ndarray-linalg`'s own `openblas-system` feature goes through `openblas-src`, whose build
//! script always compiles a downloader with a TLS stack (`openblas-build` → `ureq` →
//! `rustls` → `aws-lc-sys`, a C build) even when it only looks the system library up. This
//! crate does the look-up alone: `pkg-config openblas`, or `-lopenblas` on the default path.
//!
//! A crate that calls `ndarray-linalg` depends on this one and names it once, so that the
//! library is linked into every binary that uses it:
//!
//! ```
//! use bfm_openblas as _;
//! ```

use std::ffi::c_int;

extern "C" {
    fn openblas_set_num_threads(n: c_int);
    fn openblas_get_num_threads() -> c_int;
}

/// The number of threads OpenBLAS uses for one call.
#[allow(unsafe_code)]
pub fn num_threads() -> usize {
    // SAFETY: OpenBLAS's documented getter, no arguments.
    let n = unsafe { openblas_get_num_threads() };
    usize::try_from(n).unwrap_or(1)
}

/// Sets the number of threads OpenBLAS may use for one call (at least 1).
///
/// bfm parallelizes with rayon; OpenBLAS's own threads spin in `sched_yield` between calls
/// and take the cores from rayon's workers, and OpenBLAS's threaded LAPACK is not safe to
/// call from several threads at once. One thread is what bfm's programs set.
#[allow(unsafe_code)]
pub fn set_num_threads(n: usize) {
    let n = c_int::try_from(n.max(1)).unwrap_or(c_int::MAX);
    // SAFETY: OpenBLAS's documented setter of its thread count, called with a valid count.
    unsafe { openblas_set_num_threads(n) }
}

/// Keeps OpenBLAS on the calling thread ([`set_num_threads`]`(1)`) unless the environment
/// sets `OPENBLAS_NUM_THREADS`, which then wins. Call it before starting other threads.
pub fn single_threaded_unless_configured() {
    if std::env::var_os("OPENBLAS_NUM_THREADS").is_some() {
        return;
    }
    set_num_threads(1);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thread_count_set_is_the_one_read_back() {
        set_num_threads(1);
        assert_eq!(num_threads(), 1);
        set_num_threads(0);
        assert_eq!(num_threads(), 1, "0 threads is taken as 1");
    }
}
