//! Two exports for bench.mjs: `input(len)` makes room for the text and returns where to write
//! it, `parse()` reads it and returns the frame count (or minus the error's line).

use motif_bvh as bvh;

use std::cell::RefCell;

thread_local! {
    static INPUT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
}

#[unsafe(no_mangle)]
pub extern "C" fn input(len: usize) -> *mut u8 {
    INPUT.with_borrow_mut(|input| {
        input.clear();
        input.resize(len, 0);
        input.as_mut_ptr()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn parse() -> i64 {
    INPUT.with_borrow(|input| match std::str::from_utf8(input) {
        Ok(text) => match bvh::read(text) {
            Ok(parsed) => parsed.frames() as i64,
            Err(e) => -(e.line as i64),
        },
        Err(_) => i64::MIN,
    })
}
