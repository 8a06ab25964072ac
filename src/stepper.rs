//! Classical RK4 (docs/MODEL.md §2): one step of one flight or of several side by side in lanes.
//! Event location inside a step is crate-internal (`events`).

use crate::aero::{CoefficientModel, FlightLane};
use crate::dynamics::{ExternalLoad, FlightModel};
use crate::lanes::{Lane, LaneState, Pack, V3};
use crate::state::RigidState;
use glam::DVec3;

/// One RK4 step of size `h` from `state` at time `t`, with the wind at each stage supplied by
/// `wind(stage, stage_time, elapsed, stage_position)` (stage 0..4; see
/// [`StageClock`](crate::gust::StageClock) for `elapsed`; the position is the stage state's
/// centroid, m). The stages are k1 = f(t, s), k2 = f(t+h/2, s + h/2 k1),
/// k3 = f(t+h/2, s + h/2 k2), k4 = f(t+h, s + h k3), and s' = s + h/6 (k1 + 2k2 + 2k3 + k4);
/// the end quaternion is renormalised (post-correction).
#[inline]
pub fn rk4_step<C: CoefficientModel>(
    model: &FlightModel<C>,
    state: &RigidState,
    t: f64,
    h: f64,
    mut wind: impl FnMut(u8, f64, f64, DVec3) -> DVec3,
) -> RigidState {
    rk4_lanes(
        model,
        &LaneState::from(state),
        h,
        |stage, c, elapsed, s: &LaneState<f64>| {
            let time = if stage == 0 { t } else { t + c };
            (wind(stage, time, elapsed, s.position.into()).into(), ())
        },
    )
    .into()
}

/// [`rk4_step`] with an external load added at every stage, for `N` flights side by side in
/// the lanes of `T` (one flight alone in one lane of `f64`): lane j's wind (m/s) and load
/// ([`ExternalLoad`]) come from `stage(j, stage, stage_time, elapsed, stage_state)`, asked lane
/// by lane on that lane's own stage state (its unnormalised quaternion), for load models that
/// need the orientation, such as [`SurfacePressureLoad`](crate::wind::SurfacePressureLoad).
/// The derivative and the load's accelerations are added in lanes with the same operations
/// as for one flight, so each result is, bit for bit, that flight stepped alone.
#[inline(always)]
pub(crate) fn rk4_step_lanes_loaded<T: Pack<N> + FlightLane, const N: usize, C: CoefficientModel>(
    model: &FlightModel<C>,
    states: [&RigidState; N],
    t: [f64; N],
    h: f64,
    mut stage: impl FnMut(usize, u8, f64, f64, &RigidState) -> (DVec3, ExternalLoad),
) -> [RigidState; N] {
    rk4_lanes::<T, C, LaneLoad<T>>(
        model,
        &LaneState::pack(states),
        h,
        #[inline(always)]
        |k: u8, c: f64, elapsed: f64, s: &LaneState<T>| {
            let each: [RigidState; N] = s.unpack();
            let (mut w, mut force, mut moment) = ([DVec3::ZERO; N], [DVec3::ZERO; N], [DVec3::ZERO; N]);
            for j in 0..N {
                let time = if k == 0 { t[j] } else { t[j] + c };
                let (wind, load) = stage(j, k, time, elapsed, &each[j]);
                (w[j], force[j], moment[j]) = (wind, load.force, load.moment);
            }
            let load = LaneLoad {
                force: V3::pack(force),
                moment: V3::pack(moment),
            };
            (V3::pack(w), load)
        },
    )
    .unpack()
}

/// [`rk4_step`] for `N` flights of the same model side by side in the lanes of `T`, lane j
/// flying `states[j]` from time `t[j]` with the wind `wind(j, stage, stage_time, elapsed,
/// stage_position)`. Each flight's result is, bit for bit, what [`rk4_step`] gives for it
/// alone (the same operations, lane by lane; the wind is asked for lane by lane).
///
/// When `P::NEEDED` is false the wind is given `DVec3::ZERO` for the position: the lanes are
/// not split for a wind that does not depend on the place (the paper's uniform field), which
/// keeps that step exactly as small and fast as it was before positions were passed.
#[inline(always)]
pub(crate) fn rk4_step_lanes<T: Pack<N> + FlightLane, const N: usize, C: CoefficientModel, P: StagePositions>(
    model: &FlightModel<C>,
    states: [&RigidState; N],
    t: [f64; N],
    h: f64,
    mut wind: impl FnMut(usize, u8, f64, f64, DVec3) -> DVec3,
) -> [RigidState; N] {
    // the closure is inlined into the (possibly AVX2-compiled) lane loop, with a plain loop
    // instead of `array::from_fn`, whose adaptor stayed out of line (measured)
    rk4_lanes::<T, C, ()>(
        model,
        &LaneState::pack(states),
        h,
        #[inline(always)]
        |stage: u8, c: f64, elapsed: f64, s: &LaneState<T>| {
            let positions: [DVec3; N] = if P::NEEDED {
                s.position.unpack()
            } else {
                [DVec3::ZERO; N]
            };
            let mut w = [DVec3::ZERO; N];
            for j in 0..N {
                let time = if stage == 0 { t[j] } else { t[j] + c };
                w[j] = wind(j, stage, time, elapsed, positions[j]);
            }
            (V3::pack(w), ())
        },
    )
    .unpack()
}

/// Whether a lane step's wind needs the stage positions (see [`rk4_step_lanes`]).
pub(crate) trait StagePositions {
    /// True when the wind depends on the position.
    const NEEDED: bool;
}

/// A load added to the right-hand side at a stage: `()` for none (the paper's model), a
/// [`LaneLoad`] (each lane's [`ExternalLoad`]) for loaded flights, one or several in lanes.
pub(crate) trait StageLoad<T: Lane> {
    /// `d` with the load's accelerations added.
    fn add_to<C: CoefficientModel>(self, model: &FlightModel<C>, d: LaneState<T>) -> LaneState<T>;
}

impl<T: Lane> StageLoad<T> for () {
    #[inline(always)]
    fn add_to<C: CoefficientModel>(self, _model: &FlightModel<C>, d: LaneState<T>) -> LaneState<T> {
        d
    }
}

/// The [`ExternalLoad`]s of the lanes' flights: force (global axes, N) and moment (body
/// axes, N m), lane j flight j's.
pub(crate) struct LaneLoad<T: Lane> {
    force: V3<T>,
    moment: V3<T>,
}

impl<T: Lane> StageLoad<T> for LaneLoad<T> {
    #[inline(always)]
    fn add_to<C: CoefficientModel>(self, model: &FlightModel<C>, d: LaneState<T>) -> LaneState<T> {
        model.add_load(d, self.force, self.moment)
    }
}

/// The RK4 step over lanes; `wind(stage, c, elapsed, stage_state)` gets the stage's offset c
/// from the step's start (0, h/2, h/2, h) and the stage state, and returns the wind and the
/// stage's extra load.
///
/// The derivative is evaluated here, not in the closure: inlined into the AVX2 lane loop
/// (`target_feature`), a closure that held it would be compiled without AVX2 and call every
/// vector intrinsic out of line (measured: 10× slower).
#[inline(always)]
fn rk4_lanes<T: FlightLane, C: CoefficientModel, L: StageLoad<T>>(
    model: &FlightModel<C>,
    state: &LaneState<T>,
    h: f64,
    mut wind: impl FnMut(u8, f64, f64, &LaneState<T>) -> (V3<T>, L),
) -> LaneState<T> {
    let half = 0.5 * h;
    // The four stages in one loop, so the (inlined) derivative appears once in the machine
    // code: four copies overflow the CPU's decoded-instruction cache. Stage i evaluates
    // f(t + c_i, s + c_i k_{i−1}) and adds w_i k_i to the sum; the arithmetic, and its order,
    // are exactly those of the four stages written out (k1 + 2k2 + 2k3 + k4; w = 1 is exact).
    const WEIGHT: [f64; 4] = [1.0, 2.0, 2.0, 1.0];
    let (w, load) = wind(0, 0.0, 0.0, state);
    let mut k = load.add_to(model, model.derivative_lanes(state, w));
    let mut sum = k;
    for stage in 1..4u8 {
        let c = if stage == 3 { h } else { half };
        let elapsed = if stage == 2 { 0.0 } else { half };
        let s = state.add_scaled(T::splat(c), &k);
        let (w, load) = wind(stage, c, elapsed, &s);
        k = load.add_to(model, model.derivative_lanes(&s, w));
        let w = T::splat(WEIGHT[usize::from(stage)]);
        sum = LaneState {
            position: sum.position + k.position * w,
            velocity: sum.velocity + k.velocity * w,
            orientation: sum.orientation + k.orientation * w,
            angular_velocity: sum.angular_velocity + k.angular_velocity * w,
        };
    }
    let sixth = T::splat(h / 6.0);
    LaneState {
        position: state.position + sum.position * sixth,
        velocity: state.velocity + sum.velocity * sixth,
        orientation: (state.orientation + sum.orientation * sixth).normalize(),
        angular_velocity: state.angular_velocity + sum.angular_velocity * sixth,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn state_bits(s: &RigidState) -> [u64; 13] {
        let mut b = [0u64; 13];
        let v = [
            s.position.to_array().as_slice(),
            s.velocity.to_array().as_slice(),
            s.orientation.to_array().as_slice(),
            s.angular_velocity.to_array().as_slice(),
        ]
        .concat();
        for (o, x) in b.iter_mut().zip(v) {
            // every NaN is the same NaN here
            *o = if x.is_nan() { u64::MAX } else { x.to_bits() };
        }
        b
    }

    /// Two (and, with AVX2, four) flights stepped side by side give, each, the bits of the
    /// step taken alone, for
    /// the analytic plate (two-lane coefficients) and a table (the default pair hook), with
    /// every model switch on and off, at random states and at the branches' edges (flow
    /// along the normal, no relative flow, no rotation), and a NaN state in one lane does
    /// not touch the other.
    #[test]
    fn paired_step_is_two_single_steps_bit_for_bit() {
        use crate::aero::AeroOptions;
        use crate::aero::{AnalyticPlate, CoefficientTable};
        use crate::environment::Environment;
        use crate::plate::Plate;
        use glam::DQuat;
        fn check<C: CoefficientModel>(model: &FlightModel<C>, rng: &mut rand_pcg::Pcg64Mcg) {
            let random_state = |rng: &mut rand_pcg::Pcg64Mcg| RigidState {
                position: DVec3::new(rng.random(), 5.0 + rng.random::<f64>(), rng.random()),
                velocity: DVec3::new(
                    rng.random_range(-20.0..40.0),
                    rng.random_range(-20.0..20.0),
                    rng.random_range(-5.0..5.0),
                ),
                // deliberately not unit: RK4 stage quaternions are not
                orientation: DQuat::from_euler(glam::EulerRot::YZX, rng.random(), rng.random(), rng.random())
                    * rng.random_range(0.9..1.1),
                angular_velocity: DVec3::new(
                    rng.random_range(-9.0..9.0),
                    rng.random_range(-9.0..9.0),
                    rng.random_range(-9.0..9.0),
                ),
            };
            let wind = |stage: u8, time: f64, elapsed: f64, p: DVec3| {
                DVec3::new(
                    30.0 + time + 0.1 * p.x,
                    f64::from(stage) - 0.05 * p.y,
                    elapsed + 0.02 * p.z,
                )
            };
            let h = 0.05;
            let mut states: Vec<(RigidState, f64)> = (0..400).map(|_| (random_state(rng), rng.random())).collect();
            // stage 0 with U_p along the body normal (s = 0), with no relative flow, without rotation
            let t = 0.25;
            let along_normal = RigidState {
                velocity: DVec3::new(10.0 + t, 0.0, 0.0),
                orientation: DQuat::IDENTITY,
                ..random_state(rng)
            };
            let still = RigidState {
                velocity: DVec3::new(30.0 + t, 0.0, 0.0),
                ..random_state(rng)
            };
            let no_spin = RigidState {
                angular_velocity: DVec3::ZERO,
                ..along_normal
            };
            let nan = RigidState {
                velocity: DVec3::new(f64::NAN, 1.0, 0.0),
                ..random_state(rng)
            };
            states.extend([(along_normal, t), (still, t), (no_spin, t), (nan, t)]);
            lanes_match::<crate::lanes::F2, 2, C>(model, &states, h, wind);
            #[cfg(target_arch = "x86_64")]
            if crate::lanes::Avx2::detect().is_some() {
                // SAFETY: an `Avx2` proof was just made: the CPU has AVX2.
                unsafe { four_lanes_match(model, &states, h, wind) };
            }
            #[cfg(target_arch = "x86_64")]
            if crate::lanes::Avx512::detect().is_some() {
                // SAFETY: an `Avx512` proof was just made: the CPU has AVX-512F.
                unsafe { eight_lanes_match(model, &states, h, wind) };
            }
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f")]
        fn eight_lanes_match<C: CoefficientModel>(
            model: &FlightModel<C>,
            states: &[(RigidState, f64)],
            h: f64,
            wind: impl Fn(u8, f64, f64, DVec3) -> DVec3 + Copy,
        ) {
            lanes_match::<crate::lanes::F8, 8, C>(model, states, h, wind);
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        fn four_lanes_match<C: CoefficientModel>(
            model: &FlightModel<C>,
            states: &[(RigidState, f64)],
            h: f64,
            wind: impl Fn(u8, f64, f64, DVec3) -> DVec3 + Copy,
        ) {
            lanes_match::<crate::lanes::F4, 4, C>(model, states, h, wind);
        }
        #[inline(always)]
        fn lanes_match<T: Pack<N> + FlightLane, const N: usize, C: CoefficientModel>(
            model: &FlightModel<C>,
            states: &[(RigidState, f64)],
            h: f64,
            wind: impl Fn(u8, f64, f64, DVec3) -> DVec3 + Copy,
        ) {
            for k in 0..states.len() {
                let group: [(RigidState, f64); N] =
                    std::array::from_fn(|j| states[(k * (31 * j + 1) + 7 * j) % states.len()]);
                let stepped = rk4_step_lanes::<T, N, C, Positions>(
                    model,
                    group.each_ref().map(|g| &g.0),
                    group.map(|g| g.1),
                    h,
                    |_, stage, time, elapsed, p| wind(stage, time, elapsed, p),
                );
                for (j, (s, t)) in group.into_iter().enumerate() {
                    let alone = rk4_step(model, &s, t, h, wind);
                    assert_eq!(
                        state_bits(&stepped[j]),
                        state_bits(&alone),
                        "case {k}, lane {j} of {N}: {s:?}"
                    );
                }
            }
        }
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(8);
        let plate = Plate::roof_sheathing();
        let axis = CoefficientTable::uniform_axis(3.0);
        let table = CoefficientTable::sample(&AnalyticPlate::default(), &plate, &axis, &axis).unwrap();
        for mask in 0..8 {
            let aero = AeroOptions {
                rotational_normal_force: mask & 1 != 0,
                centre_of_pressure_moment: mask & 2 != 0,
                damping_moment: mask & 4 != 0,
                ..AeroOptions::default()
            };
            check(
                &FlightModel::new(plate, Environment::default(), aero, AnalyticPlate::default()),
                &mut rng,
            );
            check(&FlightModel::new(plate, Environment::default(), aero, &table), &mut rng);
        }
    }

    /// Positions always passed (the tests' winds depend on them).
    struct Positions;
    impl StagePositions for Positions {
        const NEEDED: bool = true;
    }

    #[test]
    fn stage_loop_is_the_written_out_rk4_bit_for_bit() {
        use crate::aero::AeroOptions;
        use crate::aero::AnalyticPlate;
        use crate::environment::Environment;
        use crate::plate::Plate;
        use glam::DQuat;
        let model = FlightModel::new(
            Plate::roof_sheathing(),
            Environment::default(),
            AeroOptions::default(),
            AnalyticPlate::default(),
        );
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(5);
        for _ in 0..200 {
            let state = RigidState {
                position: DVec3::new(rng.random(), 5.0 + rng.random::<f64>(), rng.random()),
                velocity: DVec3::new(rng.random_range(-20.0..20.0), rng.random_range(-20.0..20.0), 1.0),
                orientation: DQuat::from_euler(glam::EulerRot::YZX, rng.random(), rng.random(), rng.random()),
                angular_velocity: DVec3::new(rng.random_range(-9.0..9.0), 2.0, rng.random_range(-9.0..9.0)),
            };
            let (t, h) = (rng.random::<f64>(), 0.05);
            // a wind that depends on all three clock arguments and the stage position
            let wind = |stage: u8, time: f64, elapsed: f64, p: DVec3| {
                DVec3::new(
                    30.0 + time + 0.1 * p.x,
                    f64::from(stage) - 0.05 * p.y,
                    elapsed + 0.02 * p.z,
                )
            };
            let half = 0.5 * h;
            let k1 = model.derivative(&state, wind(0, t, 0.0, state.position));
            let s2 = state.add_scaled(half, &k1);
            let k2 = model.derivative(&s2, wind(1, t + half, half, s2.position));
            let s3 = state.add_scaled(half, &k2);
            let k3 = model.derivative(&s3, wind(2, t + half, 0.0, s3.position));
            let s4 = state.add_scaled(h, &k3);
            let k4 = model.derivative(&s4, wind(3, t + h, half, s4.position));
            let sixth = h / 6.0;
            let want = RigidState {
                position: state.position + (k1.position + 2.0 * k2.position + 2.0 * k3.position + k4.position) * sixth,
                velocity: state.velocity + (k1.velocity + 2.0 * k2.velocity + 2.0 * k3.velocity + k4.velocity) * sixth,
                orientation: (state.orientation
                    + (k1.orientation + k2.orientation * 2.0 + k3.orientation * 2.0 + k4.orientation) * sixth)
                    .normalize(),
                angular_velocity: state.angular_velocity
                    + (k1.angular_velocity
                        + 2.0 * k2.angular_velocity
                        + 2.0 * k3.angular_velocity
                        + k4.angular_velocity)
                        * sixth,
            };
            let got = rk4_step(&model, &state, t, h, wind);
            let bits = |s: &RigidState| {
                [
                    s.position.to_array(),
                    s.velocity.to_array(),
                    s.angular_velocity.to_array(),
                ]
                .concat()
                .into_iter()
                .chain(s.orientation.to_array())
                .map(f64::to_bits)
                .collect::<Vec<_>>()
            };
            assert_eq!(bits(&got), bits(&want));
        }
    }
}
