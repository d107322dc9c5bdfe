//! Any bytes: `read_bytes` returns Ok or Err without panicking, and whatever it reads writes back to
//! text that reads to the same hierarchy and values, with no warnings.
#![no_main]

use motif_bvh as bvh;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(first) = bvh::read_bytes(data) else { return };
    let written = bvh::write(&first);
    let second = bvh::read(&written).unwrap_or_else(|e| panic!("written text does not read: {e}\n{written}"));
    assert!(second.warnings.is_empty(), "{:?}", second.warnings);
    assert_eq!((first.frame_time, first.frames(), first.joints.len()), (second.frame_time, second.frames(), second.joints.len()));
    for (a, b) in first.joints.iter().zip(&second.joints) {
        assert_eq!(
            (&a.name, a.parent, a.offset, &a.channels, a.end_site),
            (&b.name, b.parent, b.offset, &b.channels, b.end_site)
        );
        // Compared per joint: a file may list CHANNELS after a child block, which moves the slots.
        for frame in 0..first.frames() {
            let n = a.channels.len();
            assert_eq!(first.frame(frame)[a.first_channel..][..n], second.frame(frame)[b.first_channel..][..n]);
        }
    }
});
