//! Numbers in messages: short, whatever the magnitude.

/// Displays an f64 in its shortest exact form, switching to scientific notation outside
/// [1e-4, 1e15): `Ts = 1e300` stays 9 characters instead of 301 digits.
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl core::fmt::Display for Num {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let x = self.0;
        let magnitude = x.abs();
        if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&magnitude) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Num;

    #[test]
    fn extreme_values_stay_short() {
        assert_eq!(Num(1e300).to_string(), "1e300");
        assert_eq!(Num(-1e-300).to_string(), "-1e-300");
        assert_eq!(Num(0.002).to_string(), "0.002");
        assert_eq!(Num(45.35).to_string(), "45.35");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        assert_eq!(Num(0.0).to_string(), "0");
        assert!(Num(f64::MAX).to_string().len() < 30);
    }
}
