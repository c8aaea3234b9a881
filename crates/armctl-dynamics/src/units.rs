//! Unit conversions at the edges: the papers quote inches, degrees and
//! pounds; everything inside armctl is SI. Call these where a number from a
//! paper or a user enters (`inches(42.5)`), never in the middle of a
//! computation.

use nalgebra::Vector3;

/// Metres per inch (exact, international inch).
pub const METRES_PER_INCH: f64 = 0.0254;
/// Kilograms per pound (exact, avoirdupois pound).
pub const KILOGRAMS_PER_POUND: f64 = 0.453_592_37;

/// Inches → metres.
pub fn inches(x: f64) -> f64 {
    x * METRES_PER_INCH
}

/// A point given in inches → metres.
pub fn inches3(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(inches(x), inches(y), inches(z))
}

/// Metres → inches (for reports that quote the paper's units).
pub fn to_inches(metres: f64) -> f64 {
    metres / METRES_PER_INCH
}

/// Degrees → radians.
pub fn degrees(x: f64) -> f64 {
    x.to_radians()
}

/// Radians → degrees (for reports).
pub fn to_degrees(radians: f64) -> f64 {
    radians.to_degrees()
}

/// Pounds (mass) → kilograms.
pub fn pounds(x: f64) -> f64 {
    x * KILOGRAMS_PER_POUND
}

/// Kilograms → pounds (for reports).
pub fn to_pounds(kg: f64) -> f64 {
    kg / KILOGRAMS_PER_POUND
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_definitions() {
        assert_eq!(inches(1.0), 0.0254);
        assert_eq!(pounds(1.0), 0.453_592_37);
        assert!((degrees(180.0) - std::f64::consts::PI).abs() < 1e-15);
        assert!((to_inches(inches(42.5)) - 42.5).abs() < 1e-12);
        assert!((to_pounds(pounds(4.0)) - 4.0).abs() < 1e-12);
        assert!((to_degrees(degrees(84.0)) - 84.0).abs() < 1e-12);
    }
}
