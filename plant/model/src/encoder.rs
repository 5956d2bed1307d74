//! The encoder reading of the link angle (Section 5: 0.018° resolution).

/// `theta` quantized to the encoder resolution (round half up); 0 turns quantization off.
/// A resolution so fine that θ/resolution overflows (a subnormal quantum) is finer than θ's own
/// precision: θ is its own reading then, not ±inf.
pub fn quantize(theta: f64, resolution: f64) -> f64 {
    if resolution > 0.0 {
        let reading = resolution * (theta / resolution + 0.5).floor();
        if reading.is_finite() { reading } else { theta }
    } else {
        theta
    }
}
