//! The global allocator of the `harmonic` binary and of the benchmarks: mimalloc, asked for
//! plain blocks where their alignment is guaranteed.
//!
//! Not part of the library (which forbids `unsafe`): `src/main.rs` declares it as a module of
//! the binary, and `benches/derive.rs` includes this file by path, so that the benchmarks time
//! the allocator the program ships with.
//!
//! The `mimalloc` crate's allocator calls `mi_malloc_aligned` for every request. A request
//! whose alignment is at most 16 bytes and at most its size (a Rust layout's size is a
//! multiple of its alignment) is served aligned by plain `mi_malloc`, as by C `malloc`: every
//! block is aligned to 8 bytes, and to 16 (`MI_MAX_ALIGN_SIZE`, `max_align_t`) when it is at
//! least that large. This is the rule of Rust's own `System` allocator on Unix, and it skips
//! the aligned path's checks (about 3 % of the instructions of a derivation). Any other request
//! still goes to the aligned functions.

use std::alloc::{GlobalAlloc, Layout};
use std::ffi::c_void;

/// The largest alignment that plain `mi_malloc` guarantees for a block at least that large.
const PLAIN_ALIGN: usize = 16;

/// True if a block of `size` bytes from plain `mi_malloc` has alignment `align`.
fn plain(align: usize, size: usize) -> bool {
    align <= PLAIN_ALIGN && align <= size
}

/// mimalloc, through its plain entry points where they give the alignment asked for.
pub struct Allocator;

// SAFETY: every method forwards to the mimalloc function for the same request (allocate,
// allocate zeroed, free, reallocate) and returns its result; a plain function is used only
// where `plain` holds, so the block has the layout's alignment (see the module comment), and
// mimalloc frees and reallocates blocks from any of its allocation functions.
unsafe impl GlobalAlloc for Allocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: a foreign call with no preconditions beyond a power-of-two alignment,
        // which `Layout` guarantees.
        unsafe {
            if plain(layout.align(), layout.size()) {
                libmimalloc_sys::mi_malloc(layout.size()).cast()
            } else {
                libmimalloc_sys::mi_malloc_aligned(layout.size(), layout.align()).cast()
            }
        }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `alloc`.
        unsafe {
            if plain(layout.align(), layout.size()) {
                libmimalloc_sys::mi_zalloc(layout.size()).cast()
            } else {
                libmimalloc_sys::mi_zalloc_aligned(layout.size(), layout.align()).cast()
            }
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, _layout: Layout) {
        // SAFETY: `ptr` came from this allocator (the caller's contract), so from mimalloc.
        unsafe { libmimalloc_sys::mi_free(ptr.cast::<c_void>()) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: `ptr` came from this allocator with `layout` (the caller's contract); the
        // new block must keep the alignment for `new_size` bytes.
        unsafe {
            if plain(layout.align(), new_size) {
                libmimalloc_sys::mi_realloc(ptr.cast::<c_void>(), new_size).cast()
            } else {
                libmimalloc_sys::mi_realloc_aligned(ptr.cast::<c_void>(), new_size, layout.align())
                    .cast()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    /// Every size from 1 to 4096 bytes (and some large ones) at every alignment from 1 to 64,
    /// 16 blocks of each at once (so that they come from different places in a page): the
    /// blocks are aligned, zeroed when asked, and keep their contents and alignment when they
    /// grow and shrink.
    #[test]
    fn blocks_are_aligned_and_keep_their_contents() {
        use super::{Allocator, GlobalAlloc, Layout};
        let a = Allocator;
        let sizes: Vec<usize> = (1..=4096).chain([65536, 1 << 20, (1 << 20) + 8]).collect();
        for shift in 0..=6 {
            let align = 1usize << shift;
            for &size in &sizes {
                let layout = Layout::from_size_align(size, align).expect("layout");
                let grown = Layout::from_size_align(size * 2 + 1, align).expect("layout");
                let shrunk = Layout::from_size_align(size / 2 + 1, align).expect("layout");
                // SAFETY: nonzero sizes; every block is written and read only within its size
                // and freed once, with the layout it has then.
                unsafe {
                    let blocks: Vec<*mut u8> = (0..16)
                        .map(|i| {
                            let p = if i % 2 == 0 {
                                a.alloc(layout)
                            } else {
                                a.alloc_zeroed(layout)
                            };
                            assert!(!p.is_null());
                            assert_eq!(p as usize % align, 0, "size {size}, align {align}");
                            if i % 2 == 1 {
                                assert!((0..size).all(|j| *p.add(j) == 0), "zeroed {size}");
                            }
                            p.write_bytes(i as u8, size);
                            p
                        })
                        .collect();
                    for (i, &p) in blocks.iter().enumerate() {
                        let to = if i % 2 == 0 { grown } else { shrunk };
                        let q = a.realloc(p, layout, to.size());
                        assert!(!q.is_null());
                        assert_eq!(
                            q as usize % align,
                            0,
                            "{size} to {}, align {align}",
                            to.size()
                        );
                        let kept = size.min(to.size());
                        assert!(
                            (0..kept).all(|j| *q.add(j) == i as u8),
                            "contents of {size}"
                        );
                        a.dealloc(q, to);
                    }
                }
            }
        }
    }
}
