//! The CLI's readers on arbitrary bytes: `.npy` `decode` (and the
//! complex64 view of what it accepts) and `read_dca1000`, whose accepted
//! inputs must round-trip through `write_dca1000` byte for byte. A typed
//! error or a value, never a panic.

#![no_main]

use beatsim_cli::output::{adc, npy};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(array) = npy::decode(data) {
        if let Some(values) = array.complex64() {
            assert_eq!(values.len() * 8, array.data.len());
        }
    }
    let Some((head, bytes)) = data.split_first_chunk::<2>() else {
        return;
    };
    let samples = usize::from(u16::from_le_bytes(*head));
    if let Ok(codes) = adc::read_dca1000(bytes, samples) {
        let mut back = Vec::new();
        adc::write_dca1000(&codes, samples, &mut back).expect("whole rows");
        assert_eq!(back, bytes);
    }
});
