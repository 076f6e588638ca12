//! Numbers as the report's tables and the run summary print them.

/// `x` with four significant digits (scientific outside [1e-3, 1e6)); `n/a` when not
/// finite.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// `a / b` with three significant digits; `n/a` unless both are finite and `b` is not 0.
pub fn ratio(a: f64, b: f64) -> String {
    if a.is_finite() && b.is_finite() && b != 0.0 {
        let r = a / b;
        if r == 0.0 {
            return "0".into();
        }
        let decimals = (2 - r.abs().log10().floor() as i32).max(0) as usize;
        format!("{r:.decimals$}")
    } else {
        "n/a".into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_significant_digits_and_not_a_number() {
        assert_eq!(num(0.026123), "0.02612");
        assert_eq!(num(812.34), "812.3");
        assert_eq!(num(12345.0), "12345");
        assert_eq!(num(-1.5), "-1.500");
        assert_eq!(num(2.5e-5), "2.500e-5");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::NAN), "n/a");
        assert_eq!(ratio(1.0, 8.0), "0.125");
        assert_eq!(ratio(30.0, 2.0), "15.0");
        assert_eq!(ratio(1.0, 0.0), "n/a");
    }
}
