//! The allocation bound: a global allocator (installed by the runner with
//! `#[global_allocator]`) that refuses any single request above
//! [`MAX_ALLOCATION`], after saving the input being fed.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering};

/// The largest single allocation an input may cause (256 MiB): far above
/// what any valid scenario, rule file or frame needs, far below a machine's
/// memory, so an input that makes a parser reserve by a count it read is
/// caught instead of taking the machine down.
pub const MAX_ALLOCATION: usize = 256 << 20;

static CURRENT: AtomicPtr<u8> = AtomicPtr::new(std::ptr::null_mut());
static CURRENT_LEN: AtomicUsize = AtomicUsize::new(0);

/// The system allocator with [`MAX_ALLOCATION`] as a bound per request.
pub struct BoundedAlloc;

// SAFETY: every call forwards to `System` with the caller's layout, except
// an oversized request, which never reaches it (the process aborts, as on
// a failed allocation); nothing here allocates or unwinds.
unsafe impl GlobalAlloc for BoundedAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.size() > MAX_ALLOCATION {
            abort_with_current(
                b"fuzz: an input asked for more than MAX_ALLOCATION bytes at once\n",
            );
        }
        // SAFETY: forwarded as received.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if layout.size() > MAX_ALLOCATION {
            abort_with_current(
                b"fuzz: an input asked for more than MAX_ALLOCATION bytes at once\n",
            );
        }
        // SAFETY: forwarded as received.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > MAX_ALLOCATION {
            abort_with_current(
                b"fuzz: an input asked for more than MAX_ALLOCATION bytes at once\n",
            );
        }
        // SAFETY: forwarded as received.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Records the input being fed (it must outlive the call it is fed to).
pub(crate) fn set_current(input: &[u8]) {
    CURRENT_LEN.store(input.len(), Ordering::SeqCst);
    CURRENT.store(input.as_ptr().cast_mut(), Ordering::SeqCst);
}

/// No input is being fed.
pub(crate) fn clear_current() {
    CURRENT.store(std::ptr::null_mut(), Ordering::SeqCst);
    CURRENT_LEN.store(0, Ordering::SeqCst);
}

/// Writes `why` to stderr and the input being fed to `fuzz-finding.bin`,
/// then aborts; allocates nothing (it may run inside the allocator).
pub(crate) fn abort_with_current(why: &[u8]) -> ! {
    let (ptr, len) = (
        CURRENT.load(Ordering::SeqCst),
        CURRENT_LEN.load(Ordering::SeqCst),
    );
    // SAFETY: plain libc calls on a static path and buffers that live
    // while the harness feeds the input (set_current's contract).
    unsafe {
        libc::write(2, why.as_ptr().cast(), why.len());
        if !ptr.is_null() {
            let fd = libc::open(
                c"fuzz-finding.bin".as_ptr(),
                libc::O_WRONLY | libc::O_CREAT | libc::O_TRUNC,
                0o644,
            );
            if fd >= 0 {
                libc::write(fd, ptr.cast(), len);
                libc::close(fd);
                let note = b"fuzz: the input is in fuzz-finding.bin\n";
                libc::write(2, note.as_ptr().cast(), note.len());
            }
        }
    }
    std::process::abort()
}
