//! Geometry helpers shared by the targets, the fields and the presets.

use glam::DVec3;

/// Rotation R_y(a) about the vertical y axis by `a` (radians), docs/MODEL.md §7:
/// x' = x cos a + z sin a, y' = y, z' = −x sin a + z cos a.
#[inline]
pub fn rotate_y(v: DVec3, a: f64) -> DVec3 {
    rotate_y_sin_cos(v, a.sin_cos())
}

/// [`rotate_y`] with `a.sin_cos()` given, for callers that turn many vectors by one angle.
#[inline]
pub(crate) fn rotate_y_sin_cos(v: DVec3, (s, c): (f64, f64)) -> DVec3 {
    DVec3::new(v.x * c + v.z * s, v.y, -v.x * s + v.z * c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotate_y_by_hand() {
        // a quarter turn takes +x to −z and +z to +x; the vertical is untouched
        let q = std::f64::consts::FRAC_PI_2;
        let x = rotate_y(DVec3::X, q);
        let z = rotate_y(DVec3::Z, q);
        assert!((x - DVec3::NEG_Z).length() < 1e-15 && (z - DVec3::X).length() < 1e-15);
        assert_eq!(rotate_y(DVec3::Y, 0.7), DVec3::Y);
        // lengths are kept and −a undoes a
        let v = DVec3::new(1.5, -2.0, 3.25);
        assert!((rotate_y(rotate_y(v, 0.4), -0.4) - v).length() < 1e-14);
        assert!((rotate_y(v, 1.1).length() - v.length()).abs() < 1e-14);
    }
}
