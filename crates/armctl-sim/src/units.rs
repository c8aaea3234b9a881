//! Named conversions at the edges (scenario files, paper settings); SI inside.

/// Inches to metres.
pub fn inches(x: f64) -> f64 {
    x * 0.0254
}
/// Pounds (mass) to kilograms.
pub fn pounds(x: f64) -> f64 {
    x * 0.453_592_37
}
/// Degrees to radians.
pub fn degrees(x: f64) -> f64 {
    x.to_radians()
}
