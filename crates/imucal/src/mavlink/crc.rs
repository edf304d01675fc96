//! CRC-16/MCRF4XX, the checksum MAVLink calls X.25: polynomial 0x1021 reflected (0x8408),
//! initial value 0xFFFF, no final XOR. MAVLink runs it over the frame from the length byte
//! to the end of the payload, then over the message's CRC_EXTRA byte
//! (<https://mavlink.io/en/guide/serialization.html#checksum>). This is the byte-wise form
//! of the reference `crc_accumulate` in the C library's `checksum.h`.

/// A running CRC-16/MCRF4XX.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Crc16(u16);

impl Default for Crc16 {
    fn default() -> Self {
        Self::new()
    }
}

impl Crc16 {
    /// The initial state, 0xFFFF.
    pub const fn new() -> Self {
        Crc16(0xFFFF)
    }

    /// Adds one byte.
    pub fn push(&mut self, byte: u8) {
        let mut t = byte ^ (self.0 & 0xFF) as u8;
        t ^= t << 4;
        let t = u16::from(t);
        self.0 = (self.0 >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4);
    }

    /// Adds bytes.
    pub fn extend(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.push(b);
        }
    }

    /// The checksum so far.
    pub const fn value(&self) -> u16 {
        self.0
    }
}

/// CRC-16/MCRF4XX of `bytes`.
pub fn crc16_mcrf4xx(bytes: &[u8]) -> u16 {
    let mut c = Crc16::new();
    c.extend(bytes);
    c.value()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn check_value_of_the_catalogue() {
        // The catalogue's check value (Greg Cook, "Catalogue of parametrised CRC algorithms",
        // CRC-16/MCRF4XX): CRC of ASCII "123456789".
        assert_eq!(crc16_mcrf4xx(b"123456789"), 0x6F91);
        assert_eq!(crc16_mcrf4xx(b""), 0xFFFF);
    }

    #[test]
    fn matches_the_bitwise_definition() {
        // Reflected polynomial 0x8408, one bit at a time: an independent formulation.
        fn bitwise(bytes: &[u8]) -> u16 {
            let mut crc = 0xFFFFu16;
            for &b in bytes {
                crc ^= u16::from(b);
                for _ in 0..8 {
                    crc = if crc & 1 != 0 { (crc >> 1) ^ 0x8408 } else { crc >> 1 };
                }
            }
            crc
        }
        let mut rng = crate::simulate::Rng::new(300);
        let data: Vec<u8> = (0..300).map(|_| rng.next_u64() as u8).collect();
        for n in 0..data.len() {
            assert_eq!(crc16_mcrf4xx(&data[..n]), bitwise(&data[..n]), "length {n}");
        }
    }
}
