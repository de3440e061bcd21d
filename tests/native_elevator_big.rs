//! elevator(10000): a run of 40 002 actions succeeds, and the whole process (Lua heap
//! included: the embedded Lua allocates through Rust) stays within 32 MiB while it runs.

mod native_common;
use native_common::*;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Counts the bytes allocated now and the most allocated at once.
struct Counting;

static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded to `System` unchanged; only the counters are updated. A
// global allocator is the one way to measure the peak memory that the 32 MiB goal is about.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = CURRENT.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        CURRENT.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn elevator_10000_succeeds_within_32_mib() -> mlua::Result<()> {
    const FLOORS: usize = 10_000;
    let lua = elevator_floors(FLOORS as u32)?;
    PEAK.store(CURRENT.load(Ordering::Relaxed), Ordering::Relaxed);
    let (n, failure, first, last): (usize, bool, String, String) = eval(
        &lua,
        r#"local s, f = Do({{"proc_control"}}, {}, {max_depth = 10})
           return #s, f, trace({s[1], s[2]}), trace({s[#s - 1], s[#s]})"#,
    )?;
    let peak = PEAK.load(Ordering::Relaxed);
    assert_eq!((n, failure), (4 * FLOORS + 2, false));
    assert_eq!(first, "down(1) turnoff(1)");
    assert_eq!(last, "down(0) open");
    eprintln!(
        "elevator(10000): peak allocation {:.1} MiB",
        peak as f64 / (1 << 20) as f64
    );
    assert!(peak < 32 << 20, "peak allocation {} MiB", peak >> 20);
    Ok(())
}
