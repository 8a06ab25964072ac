//! A parametric building wake: the PRIME speed deficit of one building on a profile.
//!
//! PRIME ("Plume Rise Model Enhancements", Schulman, Strimaitis & Scire 2000, *J. Air & Waste
//! Manage. Assoc.* 50, 378–390) is the building-downwash model of the U.S. EPA's AERMOD. Its
//! wake formulas are used here as written in the public AERMOD/PRIME source (routines
//! `wake_scales`, `wake_dim`, `wake_u`, and `zstream` for the downwash,
//! [`BuildingWake::streamline_slope`]); the cavity *shape* is constructed as stated below.
//! (A later reading found PRIME's own shape in its routine `cavity_ht`: for a reattaching roof
//! z_c = H over the roof, then H √(1 − ((x' − L)/L_R)²) behind it, which differs from the
//! construction here by the roof zone's 0.22 R; not changed, so that the validated fields stay
//! as they were.)
//!
//! With the wind along +x, the building has along-wind length L, crosswind width W and height
//! H (the mean roof height). Coordinates: x' from the upwind face, y' across the wind from the
//! building's centre line, z' above the ground.
//!
//! **Scales** (`wake_scales`; Wilson 1979, Fackrell 1984):
//! * R = min(H, W)^{2/3} max(H, W)^{1/3}, with H and W each limited to 8 times the other;
//! * roof reattachment length L_C = 0.9 R; maximum cavity height H_R = H + 0.22 R;
//! * downwind cavity length L_R = 1.8 W / ((L/H)^{e} (1 + 0.24 W/H)), L/H clamped to
//!   [0.3, 3], e = 0.3 for W/H ≥ 1 and e = max(0, 0.3 (W/H − 0.33)/0.67) below.
//!
//! **Wake size** (`wake_dim`, x' > 0): height h_w = 1.2 R (x'/R + (H/(1.2 R))³)^{1/3} (equal
//! to H at x' = 0); half-width w_w = W/2 + (R/3)(x'/R)^{1/3}.
//!
//! **Speed deficit** (`wake_u`): Δu/u = 0.7 · ((max(0, x' − L) + R)/R)^{−2/3}, ramped linearly
//! over the roof (× x'/L for x' < L) and tapered linearly to 0 between y_min =
//! max(W/2, w_w − R/3) and w_w across the wind. Below the cavity top z_c the speed factor is
//! constant, u_c = max(0, 1 − 2 h_w Δu/(h_w + z_c)) (the wake's mean deficit over its height
//! is Δu); above it the factor rises linearly to 1 at h_w. Outside the wake (x' ≤ 0,
//! |y'| ≥ w_w or z' ≥ h_w) it is 1. The field is u = f(y) · factor · (1, 0, 0) with the
//! profile f: PRIME, like every zone model, has no vertical or lateral velocity and no
//! reversed flow.
//!
//! **Cavity top z_c (this crate's construction).** Over the roof (0 ≤ x' ≤ L), z_c = H + s(x'),
//! with Wilson's (1979) roof recirculation zone as quoted by PRIME: height 0.22 R at
//! X_C = 0.5 R from the leading edge, reattaching at L_C = 0.9 R. Its shape is taken as two
//! parabolas, s = 0.22 R (1 − (1 − x'/X_C)²) up to X_C and 0.22 R (1 − ((x' − X_C)/(L_C −
//! X_C))²) down to L_C, 0 beyond; when L_C ≥ L (no reattachment) s stays at 0.22 R after X_C,
//! so that z_c = H_R at the downwind face as in PRIME. Behind the building (L < x' < L + L_R)
//! z_c = z_c(L) √(1 − ((x' − L)/L_R)²), and 0 beyond.
//!
//! **Regularisation (this crate's choice).** PRIME's roof cavity can rise above its own wake
//! height near the leading edge, which would make the factor jump at h_w. The wake height used
//! is therefore max(h_w, z_c + 0.1 R). With it the field is continuous everywhere; it has
//! kinks (a discontinuous gradient) at x' = 0, L, X_C, L_C, L + L_R, at |y'| = y_min and w_w,
//! at z' = z_c and h_w, and at the profile's floor. RK4 keeps its order only between them.
//!
//! Inside the building's solid the formula is evaluated as outside (the field is not zero
//! there): flights end at the solid's surface when it is a target, and a solid has no air.

use super::profile::{BoundaryLayer, ProfileRatio};
use crate::elementary::cbrt;
use crate::error::{finite, finite_vec, positive, Result};
use crate::targets::Building;
use glam::DVec3;

/// PRIME's base speed deficit Δu₀/u (`dua_ua`).
const DEFICIT: f64 = 0.7;
/// Minimum thickness of the shear layer between the cavity top and the wake top, in R.
const RAMP: f64 = 0.1;

/// The building as PRIME sees it, for wind along +x.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WakeGeometry {
    /// Centre of the footprint, m (x, z); `centre.y` is the ground height at the building.
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub centre: DVec3,
    /// Along-wind length L of the footprint's projection, m.
    pub along_wind: f64,
    /// Crosswind width W of the footprint's projection, m.
    pub across_wind: f64,
    /// Building height H (mean roof height), m.
    pub height: f64,
}

impl WakeGeometry {
    /// The projection of `building` on the wind (along +x): a rectangle of width w (across
    /// the ridge) and length l (along it) at heading a projects to L = w|cos a| + l|sin a|
    /// along the wind and W = w|sin a| + l|cos a| across it; H is the mean roof height
    /// (eave + ridge)/2 (a choice for a gable roof: PRIME takes flat-topped tiers).
    pub fn of_building(building: &Building) -> Self {
        let (s, c) = building.heading().sin_cos();
        Self {
            centre: building.centre(),
            along_wind: building.width() * c.abs() + building.length() * s.abs(),
            across_wind: building.width() * s.abs() + building.length() * c.abs(),
            height: 0.5 * (building.eave_height() + building.ridge_height()),
        }
    }

    fn validate(&self) -> Result<()> {
        finite_vec("wake.centre", self.centre)?;
        positive("wake.along_wind", self.along_wind)?;
        positive("wake.across_wind", self.across_wind)?;
        positive("wake.height", self.height)?;
        Ok(())
    }
}

/// PRIME's derived scales of a [`WakeGeometry`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Scales {
    /// Upwind face, m (global x).
    upwind_x: f64,
    r: f64,
    /// L_C, m.
    reattach: f64,
    /// L_R, m.
    cavity_length: f64,
    /// z_c at the downwind face, above the ground, m.
    cavity_start: f64,
    /// (H/(1.2 R))³.
    height_match: f64,
    /// 1/R, 1/m.
    inv_r: f64,
    /// 1/L, 1/m.
    inv_l: f64,
    /// 1/x_c = 1/(0.5 R), 1/m.
    inv_xc: f64,
    /// 1/(L_C − x_c), 1/m.
    inv_fall: f64,
    /// 1/L_R, 1/m.
    inv_cavity: f64,
}

impl Scales {
    fn of(g: &WakeGeometry) -> Self {
        let (h, w, l) = (g.height, g.across_wind, g.along_wind);
        let rw = w / h;
        let rl = (l / h).clamp(0.3, 3.0);
        let (hh, ww) = (h.min(8.0 * w), w.min(8.0 * h));
        let r = hh.min(ww).powf(2.0 / 3.0) * cbrt(hh.max(ww));
        let explh = if rw < 1.0 {
            (0.3 * (rw - 0.33) / 0.67).max(0.0)
        } else {
            0.3
        };
        let cavity_length = 1.8 * w / (rl.powf(explh) * (1.0 + 0.24 * rw));
        let mut s = Self {
            upwind_x: g.centre.x - 0.5 * l,
            r,
            reattach: 0.9 * r,
            cavity_length,
            cavity_start: 0.0,
            height_match: (h / (1.2 * r)).powi(3),
            inv_r: 1.0 / r,
            inv_l: 1.0 / l,
            inv_xc: 1.0 / (0.5 * r),
            inv_fall: 1.0 / (0.9 * r - 0.5 * r),
            inv_cavity: 1.0 / cavity_length,
        };
        s.cavity_start = h + s.roof_zone(l, l);
        s
    }

    /// Height s(x') of Wilson's roof recirculation zone above the roof, m.
    #[inline]
    fn roof_zone(&self, x: f64, length: f64) -> f64 {
        let (hc, xc, lc) = (0.22 * self.r, 0.5 * self.r, self.reattach);
        if x <= 0.0 {
            0.0
        } else if x <= xc {
            let t = 1.0 - x * self.inv_xc;
            hc * (1.0 - t * t)
        } else if lc >= length {
            hc
        } else if x < lc {
            let t = (x - xc) * self.inv_fall;
            hc * (1.0 - t * t)
        } else {
            0.0
        }
    }
}

/// A boundary-layer profile with the PRIME wake of one building, for wind along +x. See the
/// module documentation for every formula and its source.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(try_from = "WakeSpec", into = "WakeSpec"))]
pub struct BuildingWake {
    profile: BoundaryLayer,
    geometry: WakeGeometry,
    scales: Scales,
    ratio: ProfileRatio,
}

/// Serialised form of a [`BuildingWake`].
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
struct WakeSpec {
    profile: BoundaryLayer,
    geometry: WakeGeometry,
}

#[cfg(feature = "serde")]
impl TryFrom<WakeSpec> for BuildingWake {
    type Error = crate::error::Error;
    fn try_from(s: WakeSpec) -> Result<Self> {
        BuildingWake::new(s.profile, s.geometry)
    }
}

#[cfg(feature = "serde")]
impl From<BuildingWake> for WakeSpec {
    fn from(w: BuildingWake) -> Self {
        WakeSpec {
            profile: w.profile,
            geometry: w.geometry,
        }
    }
}

impl BuildingWake {
    /// The wake of `geometry` on `profile`. Errors: an invalid profile, a non-finite centre,
    /// or a size ≤ 0 (a zero-size building).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming the profile's or the
    /// geometry's bad parameter (a non-finite centre, a size ≤ 0).
    pub fn new(profile: BoundaryLayer, geometry: WakeGeometry) -> Result<Self> {
        profile.validate()?;
        geometry.validate()?;
        Ok(Self {
            profile,
            geometry,
            scales: Scales::of(&geometry),
            ratio: profile.ratio_evaluator(),
        })
    }

    /// The wake of `building` (projected on the wind by [`WakeGeometry::of_building`]).
    ///
    /// # Errors
    /// Those of [`new`](Self::new).
    pub fn of_building(profile: BoundaryLayer, building: &Building) -> Result<Self> {
        Self::new(profile, WakeGeometry::of_building(building))
    }

    /// The profile.
    pub fn profile(&self) -> &BoundaryLayer {
        &self.profile
    }
    /// The geometry.
    pub fn geometry(&self) -> &WakeGeometry {
        &self.geometry
    }
    /// PRIME's scale length R, m.
    pub fn scale_length(&self) -> f64 {
        self.scales.r
    }
    /// PRIME's downwind cavity length L_R, m.
    pub fn cavity_length(&self) -> f64 {
        self.scales.cavity_length
    }

    /// Cavity top z_c above the ground at x' from the upwind face, m (0 outside the cavity).
    pub fn cavity_top(&self, x: f64) -> f64 {
        let (h, l) = (self.geometry.height, self.geometry.along_wind);
        let s = &self.scales;
        if x <= 0.0 {
            0.0
        } else if x <= l {
            h + s.roof_zone(x, l)
        } else if x < l + s.cavity_length {
            let t = (x - l) * s.inv_cavity;
            s.cavity_start * (1.0 - t * t).sqrt()
        } else {
            0.0
        }
    }

    /// The wake's height h_w at x' from the upwind face with the cavity top `zc` there, m
    /// (PRIME's `wake_dim`, regularised to at least z_c + 0.1 R: the module docs).
    #[inline]
    fn wake_height(&self, x: f64, zc: f64) -> f64 {
        let r = self.scales.r;
        (1.2 * r * cbrt(x * self.scales.inv_r + self.scales.height_match)).max(zc + RAMP * r)
    }

    /// PRIME's speed factor u/u_a at a global position (1 outside the wake).
    pub fn speed_factor(&self, position: DVec3) -> f64 {
        let x = position.x - self.scales.upwind_x;
        if x <= 0.0 {
            return 1.0;
        }
        let zc = self.cavity_top(x);
        self.speed_factor_in(position, x, zc, self.wake_height(x, zc))
    }

    /// [`speed_factor`](Self::speed_factor) and [`streamline_slope`](Self::streamline_slope)
    /// at one position, the cavity top and the wake's height computed once for both (the
    /// same bits as the two asked apart).
    #[inline]
    pub fn speed_factor_and_slope(&self, position: DVec3) -> (f64, f64) {
        let x = position.x - self.scales.upwind_x;
        if x <= 0.0 {
            return (1.0, 0.0);
        }
        let zc = self.cavity_top(x);
        let hw = self.wake_height(x, zc);
        (
            self.speed_factor_in(position, x, zc, hw),
            self.streamline_slope_in(position, x, hw),
        )
    }

    /// [`speed_factor`](Self::speed_factor) at x' = `x` > 0 from the upwind face, with the
    /// cavity top `zc` and the wake's height `hw` there.
    #[inline]
    fn speed_factor_in(&self, position: DVec3, x: f64, zc: f64, hw: f64) -> f64 {
        let g = &self.geometry;
        let s = &self.scales;
        let z = position.y - g.centre.y;
        let y = (position.z - g.centre.z).abs();
        let (l, w, r) = (g.along_wind, g.across_wind, s.r);
        let xr = x * s.inv_r;
        if z >= hw {
            return 1.0;
        }
        let mut du = DEFICIT;
        // within the building's half-width the point is inside the wake's width and before
        // its lateral taper (w_w ≥ y_min ≥ W/2), so w_w is not needed there
        if y >= 0.5 * w {
            let ww = 0.5 * w + (r / 3.0) * cbrt(xr);
            if y >= ww {
                return 1.0;
            }
            let ymin = (0.5 * w).max(ww - r / 3.0);
            if y > ymin {
                du *= 1.0 - (y - ymin) / (ww - ymin);
            }
        }
        // Δu = Δu₀ ((x' − L)⁺/R + 1)^(−2/3), ramped by x'/L over the roof;
        // u_c = max(1 − 2 h_w Δu/(h_w + z_c), 0), and above z_c, u = u_c + (1 − u_c)(z − z_c)/(h_w − z_c).
        // With 1 − u_c = n/d, n = 2 h_w Δu₀ ramp, d = (h_w + z_c) c², the unclamped
        // u = 1 − n (h_w − z)/(d (h_w − z_c)): one division on every path
        let c = cbrt((x - l).max(0.0) * s.inv_r + 1.0);
        let ramp = if x < l { x * s.inv_l } else { 1.0 };
        let n = 2.0 * hw * du * ramp;
        let d = (hw + zc) * (c * c);
        if n >= d {
            // u_c clamped at 0
            return if z <= zc { 0.0 } else { (z - zc) / (hw - zc) };
        }
        if z <= zc {
            1.0 - n / d
        } else {
            1.0 - n * (hw - z) / (d * (hw - zc))
        }
    }

    /// Distance behind the leeward face of the wake's projected box, m (≤ 0 upwind of it).
    pub fn behind(&self, position: DVec3) -> f64 {
        position.x - self.scales.upwind_x - self.geometry.along_wind
    }

    /// The shape of the reversed flow in the near-wake cavity behind the leeward face, in
    /// [0, 1] (0 outside the cavity). The cavity is the Röckle (1990) lee cavity of QES-Winds
    /// and URock (read in their public source: `PolygonWake.cpp`, `InitWindField.py`; the
    /// papers not read): d ≤ d_n = L_R √((1 − (y'/(W/2))²)(1 − (z'/H)²)), d the distance behind
    /// the leeward face, L_R PRIME's (Fackrell's) cavity length. The reversal's lateral factor
    /// √(1 − |y'|/(W/2)) is URock's and QES-Winds'. Along the wind their −(1 − d/d_n)² puts the
    /// strongest reversal at the wall, which measurements do not show: behind a cube in a
    /// simulated atmospheric boundary layer (Snyder & Lawson 1994, U.S. EPA, read in the
    /// public data files) the reverse flow at z = 0.1 H is −0.13/−0.21/−0.25/−0.12 U(H) at
    /// d = 0.1/0.25/0.5/1.0 H, peaking near the middle. So the shape along the wind is
    /// F(t) = (27/4) t (1 − t)², t = d/d_n (peak 1 at t = 1/3; this crate's form, **fitted**
    /// to those four points with the cube's L_R = 1.45 H: 0.10/0.20/0.25/0.11 at a peak of
    /// 0.25 U(H)). Continuous: 0 at the wall, on the cavity's surface and outside.
    pub fn cavity_reversal(&self, position: DVec3) -> f64 {
        self.cavity(position).1
    }

    /// (d, |y'|/(W/2), z'/H) of a point behind the projected box's leeward face, below its
    /// height and within its half-width (what the cavity and the canyon share); `None`
    /// elsewhere. z' below the ground counts as 0.
    fn lee_point(&self, position: DVec3) -> Option<(f64, f64, f64)> {
        let g = &self.geometry;
        let d = self.behind(position);
        if d <= 0.0 {
            return None;
        }
        let z = (position.y - g.centre.y).max(0.0);
        let half = 0.5 * g.across_wind;
        let y = (position.z - g.centre.z).abs();
        if z >= g.height || y >= half {
            return None;
        }
        Some((d, y / half, z / g.height))
    }

    /// (b, F(t) √(1 − |y'|/(W/2))) in the lee cavity, (0, 0) outside: b = min(1, d/(0.1 R))
    /// (1 − t²) the weight with which the cavity's reversed flow replaces the rest of the field
    /// (ramped in behind the leeward face, 0 on the cavity's surface — this crate's blend:
    /// QES-Winds and URock replace the field in the cavity outright), and the reversal's shape
    /// ([`cavity_reversal`](Self::cavity_reversal)).
    pub fn cavity(&self, position: DVec3) -> (f64, f64) {
        let Some((d, ry, rz)) = self.lee_point(position) else {
            return (0.0, 0.0);
        };
        let dn = self.scales.cavity_length * ((1.0 - ry * ry) * (1.0 - rz * rz)).sqrt();
        if d >= dn {
            return (0.0, 0.0);
        }
        let t = d / dn;
        // the replacement ramps in over 0.1 R behind the projected box's leeward face (at an
        // oblique wind that face stands apart from the walls, where nothing else fades it)
        let ramp = (d / (RAMP * self.scales.r)).min(1.0);
        (
            ramp * (1.0 - t * t),
            6.75 * t * (1.0 - t) * (1.0 - t) * (1.0 - ry).sqrt(),
        )
    }

    /// (b, shape) of a street canyon of spacing `spacing` (m, the gap to the next building
    /// downwind, closer than the cavity's length L_R): where the next building stands inside
    /// the cavity, QES-Winds and URock replace the cavity with a canyon vortex whose
    /// streamwise velocity is −U(H) (x/(S/2))((S − x)/(S/2)), x behind the lee face (read in
    /// their public source, as for [`cavity_reversal`](Self::cavity_reversal)). Here its shape
    /// along the gap is that parabola, 4 t (1 − t) of t = x/S (peak 1 mid-gap, 0 at both
    /// walls); across the wind it keeps the cavity's √(1 − |y'|/(W/2)), and with height it
    /// falls as 1 − (z'/H)² to 0 at the upwind building's height (**assumed**: the canyon
    /// formula has none; the computed street's gap falls from −0.36 at 1 m to −0.10 U_ref at
    /// 5 m of 6.8). The weight with which it replaces the field is (1 − (z'/H)²)(1 −
    /// (y'/(W/2))²) min(1, 8 t (1 − t)) (this crate's blend: continuous at the walls and the
    /// canyon's top and sides).
    pub fn canyon(&self, position: DVec3, spacing: f64) -> (f64, f64) {
        let Some((d, ry, rz)) = self.lee_point(position).filter(|p| p.0 < spacing) else {
            return (0.0, 0.0);
        };
        let t = d / spacing;
        let vertical = 1.0 - rz * rz;
        (
            vertical * (1.0 - ry * ry) * (8.0 * t * (1.0 - t)).min(1.0),
            4.0 * t * (1.0 - t) * vertical * (1.0 - ry).sqrt(),
        )
    }

    /// The gap from this building's leeward face to `other`'s upwind face when `other` stands
    /// in this building's cavity — downwind, closer than L_R, across the wind covering at
    /// least half of this building's width (this crate's rule for a street canyon) — m.
    pub fn canyon_spacing(&self, other: &WakeGeometry) -> Option<f64> {
        let g = &self.geometry;
        let gap = (other.centre.x - 0.5 * other.along_wind) - (g.centre.x + 0.5 * g.along_wind);
        let lo = (g.centre.z - 0.5 * g.across_wind).max(other.centre.z - 0.5 * other.across_wind);
        let hi = (g.centre.z + 0.5 * g.across_wind).min(other.centre.z + 0.5 * other.across_wind);
        (gap > 0.0 && gap < self.scales.cavity_length && hi - lo >= 0.5 * g.across_wind).then_some(gap)
    }

    /// PRIME's streamline slope w/u behind the building (x' > L; 0 elsewhere), from AERMOD's
    /// PRIME routine `zstream` (L. Schulman, J. Scire; read in the public AERMOD source,
    /// `prime.f90` of EPA AERMOD v24142, as mirrored on GitHub; the paper itself not read):
    /// at the roof height H the slope descends along s(x') = (H_R − H)(R − 2x')/(L − R/2 +
    /// L_R)² to s_LR = −2 (H_R − H)/(L − R/2 + L_R) at the cavity's end x' = L + L_R, then
    /// s_LR R/(x' − (L + L_R − R)) in the far wake; above H it falls as R/(z' − H + R), below as
    /// (z'/H)^p with p = 0.3 (× (H/2W)² when H/W ≥ 2); across the wind it is whole within the
    /// building's half-width W/2, falls linearly as 1 + 3 (W/2 − |y'|)/R to 0 at W/2 + R/3.
    /// Negative: a downwash. PRIME's ascent zones upwind of and over the building are not
    /// used (the roof's own flow is [`BuildingFlow`](super::BuildingFlow)'s). PRIME's slope
    /// has no top; here it fades to 0 over the 0.2 R below the wake's height h_w and is 0
    /// above it (this crate's regularisation).
    pub fn streamline_slope(&self, position: DVec3) -> f64 {
        let x = position.x - self.scales.upwind_x;
        if x <= self.geometry.along_wind {
            return 0.0;
        }
        let zc = self.cavity_top(x);
        self.streamline_slope_in(position, x, self.wake_height(x, zc))
    }

    /// [`streamline_slope`](Self::streamline_slope) at x' = `x` from the upwind face, with
    /// the wake's height `hw` there.
    #[inline]
    fn streamline_slope_in(&self, position: DVec3, x: f64, hw: f64) -> f64 {
        let g = &self.geometry;
        let s = &self.scales;
        let (l, w, h, r) = (g.along_wind, g.across_wind, g.height, s.r);
        if x <= l {
            return 0.0;
        }
        let y = (position.z - g.centre.z).abs();
        let lateral = if y <= 0.5 * w {
            1.0
        } else if y <= 0.5 * w + r / 3.0 {
            1.0 + 3.0 * (0.5 * w - y) / r
        } else {
            return 0.0;
        };
        let rise = 0.22 * r; // H_R − H
        let span = l - 0.5 * r + s.cavity_length;
        let end = l + s.cavity_length;
        let at_roof = if x <= end {
            rise * (r - 2.0 * x) / (span * span)
        } else {
            -2.0 * rise / span * r / (x - (end - r))
        };
        let z = (position.y - g.centre.y).max(0.0);
        // PRIME's slope has no top (the plume rise it serves stays in the wake): here it
        // ends at the wake's height h_w, faded out over the 0.2 R below it (this crate's
        // regularisation, so that the field above the wake is the profile)
        if z >= hw {
            return 0.0;
        }
        let top = 1.0 - super::smoothstep((z - (hw - 0.2 * r)) / (0.2 * r));
        let vertical = if z >= h {
            r / (z - h + r)
        } else {
            let p = if h / w >= 2.0 {
                0.3 * (h / (2.0 * w)).powi(2)
            } else {
                0.3
            };
            (z / h).powf(p)
        };
        at_roof * vertical * lateral * top
    }

    /// Normalised velocity f(y) · (u/u_a) · (1, 0, 0).
    #[inline]
    pub fn velocity(&self, position: DVec3, _time: f64) -> DVec3 {
        let f = self.ratio.at(position.y);
        if f == 0.0 {
            return DVec3::ZERO;
        }
        DVec3::new(f * self.speed_factor(position), 0.0, 0.0)
    }

    /// Checks the parameters (they are checked at construction; this re-checks a value that
    /// was built by hand).
    ///
    /// # Errors
    /// Those of [`new`](Self::new).
    pub fn validate(&self) -> Result<()> {
        self.profile.validate()?;
        self.geometry.validate()?;
        finite("wake.scale_length", self.scales.r)?;
        Ok(())
    }
}

impl super::WindField for BuildingWake {
    fn velocity(&self, position: DVec3, time: f64) -> DVec3 {
        BuildingWake::velocity(self, position, time)
    }
    fn validate(&self) -> Result<()> {
        BuildingWake::validate(self)
    }
}

#[cfg(test)]
#[path = "wake_tests.rs"]
mod tests;
