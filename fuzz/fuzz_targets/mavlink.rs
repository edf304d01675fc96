//! MAVLink framer fed in random chunkings: the first bytes are the chunk sizes, the rest the
//! stream. The frames found must not depend on the chunking.
#![no_main]
use imucal::mavlink::{decode_all, FrameDecoder};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&n_sizes, rest)) = data.split_first() else { return };
    let n_sizes = usize::from(n_sizes % 16).min(rest.len());
    let (sizes, stream) = rest.split_at(n_sizes);
    let mut decoder = FrameDecoder::new();
    let mut frames = Vec::new();
    let mut at = 0;
    let mut k = 0;
    while at < stream.len() {
        let size = sizes.get(k % sizes.len().max(1)).map_or(stream.len(), |&s| usize::from(s) + 1);
        let end = (at + size).min(stream.len());
        decoder.push(&stream[at..end]);
        while let Some(f) = decoder.next_frame() {
            frames.push(f);
        }
        at = end;
        k += 1;
    }
    decoder.finish();
    while let Some(f) = decoder.next_frame() {
        frames.push(f);
    }
    let (whole, _) = decode_all(stream);
    assert_eq!(frames.len(), whole.len(), "chunking changed the frames found");
    for (a, b) in frames.iter().zip(&whole) {
        assert_eq!((a.offset, a.len), (b.offset, b.len), "chunking moved a frame");
    }
});
