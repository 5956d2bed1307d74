//! The hashes of the layer: FNV-1a, small and deterministic on every platform.

/// FNV-1a, 64 bit: the checksum of a serialized state.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// FNV-1a, 128 bit: the hash behind the GUID.
pub fn fnv1a128(bytes: &[u8]) -> u128 {
    let mut hash: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    for &b in bytes {
        hash ^= u128::from(b);
        hash = hash.wrapping_mul(0x0000_0000_0100_0000_0000_0000_0000_013b);
    }
    hash
}

/// The GUID of a modelDescription.xml: the FNV-1a 128 hash of the XML rendered with an empty
/// `guid` attribute, formatted as a UUID.
pub fn guid_of(xml_with_empty_guid: &str) -> String {
    let hex = format!("{:032x}", fnv1a128(xml_with_empty_guid.as_bytes()));
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}
