//! Streaming, mergeable, bit-reproducible summaries of a Monte Carlo run.

use super::outcome::FailureKind;
use super::RunKey;
use crate::error::{Error, Result};
use crate::stats::{Descriptive, Moments};
use std::ops::Range;

/// Counts of flights by result.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Tally {
    /// Flights attempted.
    pub flights: u64,
    /// Flights that ended on a surface (the ground, a building or a custom terminal target).
    pub landed: u64,
    /// Of those, flights that ended off the ground: on a building or on a custom
    /// [`Terminal`](crate::targets::Terminal) target (the name is kept for the serde form).
    #[cfg_attr(feature = "serde", serde(default))]
    pub building_contacts: u64,
    /// Failures: no impact before the time limit.
    pub time_limit: u64,
    /// Failures: non-finite state.
    pub non_finite: u64,
    /// Failures: sampled V_H not finite and > 0.
    pub invalid_wind_speed: u64,
    /// Failures: the time step is above the stable limit for the flight's wind.
    #[cfg_attr(feature = "serde", serde(default))]
    pub time_step_too_large: u64,
}

impl Tally {
    fn add(&mut self, o: &Tally) {
        self.flights += o.flights;
        self.landed += o.landed;
        self.building_contacts += o.building_contacts;
        self.time_limit += o.time_limit;
        self.non_finite += o.non_finite;
        self.invalid_wind_speed += o.invalid_wind_speed;
        self.time_step_too_large += o.time_step_too_large;
    }
    /// All failures.
    pub fn failed(&self) -> u64 {
        self.time_limit + self.non_finite + self.invalid_wind_speed + self.time_step_too_large
    }
    /// Flights that ended on the ground (the ones the landing statistics cover).
    pub fn ground_landings(&self) -> u64 {
        self.landed - self.building_contacts
    }
    /// Fraction of the attempted flights that ended on a building (NaN for no flights).
    pub fn contact_fraction(&self) -> f64 {
        self.building_contacts as f64 / self.flights as f64
    }
}

/// What the summaries take from one flight that ended on a surface, computed once per flight
/// ([`SummaryRecord::new`]) and fed to both the chunk summary and the flight's
/// [`FlightOutcome`](super::FlightOutcome): V̄ is normalised here and nowhere else.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SummaryRecord {
    /// Whether the flight ended off the ground (on a building or a custom terminal target).
    pub(crate) off_ground: bool,
    /// Sampled V_H, m/s.
    pub(crate) wind_speed: f64,
    /// Flight time, s.
    pub(crate) flight_time: f64,
    /// Contact point x and z, m.
    pub(crate) x: f64,
    pub(crate) z: f64,
    /// V̄_mag = |v|/V_H and V̄_x = v_x/V_H at the contact.
    pub(crate) v_mag: f64,
    pub(crate) v_x: f64,
}

impl SummaryRecord {
    /// The record of a flight of V_H `wind_speed` that ended at `contact`.
    #[inline]
    pub(crate) fn new(wind_speed: f64, contact: &crate::impact::Contact) -> Self {
        let (p, v) = (contact.position, contact.velocity);
        Self {
            off_ground: contact.surface != crate::impact::Surface::Ground,
            wind_speed,
            flight_time: contact.time,
            x: p.x,
            z: p.z,
            v_mag: v.length() / wind_speed,
            v_x: v.x / wind_speed,
        }
    }
}

/// The summarised quantities, one line each after the record's name: `field: "doc" = value;`
/// (`value` an expression of the [`SummaryRecord`] record `r`). Generates
/// [`QuantityMoments`] (with its push and merge), [`QuantityStats`] and the per-quantity
/// fields of [`SummaryStats`], so a new statistic is one line here.
macro_rules! quantities {
    (|$r:ident| $($field:ident: $doc:literal = $value:expr;)*) => {
        /// Streaming moments of the summarised quantities over a set of flights. "SummaryRecord" is
        /// the contact point: on the ground in [`ChunkSummary::moments`], on a building in
        /// [`ChunkSummary::contact_moments`].
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
        pub struct QuantityMoments {
            $(#[doc = $doc] pub $field: Moments,)*
        }

        /// Finished statistics of the summarised quantities of one group of flights.
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
        pub struct QuantityStats {
            $(#[doc = $doc] pub $field: Descriptive,)*
        }

        /// Finished statistics of a summary. The landing statistics cover the flights that
        /// landed on the ground (the panels that escaped every building); those that ended on
        /// a building are in [`contacts`](Self::contacts), and their share is
        /// [`Tally::contact_fraction`].
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
        pub struct SummaryStats {
            /// Counts.
            pub tally: Tally,
            /// Statistics of the flights that ended on a building (None when none did).
            pub contacts: Option<QuantityStats>,
            $(#[doc = $doc] pub $field: Descriptive,)*
        }

        impl QuantityMoments {
            /// Finished statistics.
            pub fn describe(&self) -> QuantityStats {
                QuantityStats { $($field: self.$field.describe(),)* }
            }

            fn merge(&self, o: &QuantityMoments) -> QuantityMoments {
                QuantityMoments { $($field: self.$field.merge(&o.$field),)* }
            }

            #[inline]
            fn push(&mut self, $r: &SummaryRecord) {
                $(self.$field.push($value);)*
            }
        }

        impl SummaryStats {
            fn new(tally: Tally, contacts: Option<QuantityStats>, ground: QuantityStats) -> Self {
                Self { tally, contacts, $($field: ground.$field,)* }
            }
        }
    };
}

quantities! {
    |r|
    landing_x: "Contact (landing) x, m." = r.x;
    landing_z: "Contact (landing) z, m." = r.z;
    flight_time: "Flight time, s." = r.flight_time;
    v_mag: "V̄_mag = |v|/V_H at the contact." = r.v_mag;
    v_x: "V̄_x = v_x/V_H at the contact." = r.v_x;
    wind_speed: "Sampled V_H of the flights, m/s." = r.wind_speed;
}

/// Summary of the flights of one reduction chunk (a piece of `[k·C, (k+1)·C)`).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ChunkSummary {
    /// First flight index covered.
    pub start: u64,
    /// One past the last flight index covered.
    pub end: u64,
    /// Counts.
    pub tally: Tally,
    /// Moments of the flights that landed on the ground, pushed in index order.
    pub moments: QuantityMoments,
    /// Moments of the flights that ended on a building, pushed in index order.
    #[cfg_attr(feature = "serde", serde(default))]
    pub contact_moments: QuantityMoments,
}

impl ChunkSummary {
    pub(crate) fn new(start: u64) -> Self {
        Self {
            start,
            end: start,
            tally: Tally::default(),
            moments: QuantityMoments::default(),
            contact_moments: QuantityMoments::default(),
        }
    }

    /// Adds the next flight (index `end`), which ended on a surface.
    #[inline]
    pub(crate) fn push_landed(&mut self, landing: &SummaryRecord) {
        self.end += 1;
        self.tally.flights += 1;
        self.tally.landed += 1;
        self.tally.building_contacts += u64::from(landing.off_ground);
        let m = if landing.off_ground {
            &mut self.contact_moments
        } else {
            &mut self.moments
        };
        m.push(landing);
    }

    /// Adds the next flight (index `end`) that failed.
    #[inline]
    pub(crate) fn push_failed(&mut self, kind: FailureKind) {
        self.end += 1;
        self.tally.flights += 1;
        match kind {
            FailureKind::TimeLimit => self.tally.time_limit += 1,
            FailureKind::NonFinite => self.tally.non_finite += 1,
            FailureKind::InvalidWindSpeed => self.tally.invalid_wind_speed += 1,
            FailureKind::TimeStepTooLarge => self.tally.time_step_too_large += 1,
        }
    }
}

/// Summary of a run or a shard: the chunk summaries in index order.
///
/// Statistics are obtained by folding the chunks left to right ([`Summary::totals`]), so a
/// summary is bit-identical for any thread count. Shards merge with [`Summary::merge`]: when
/// the shard boundary is a multiple of the chunk size the merged summary equals that of one
/// run over the whole range exactly; otherwise the two pieces of the split chunk are combined
/// by the (Pébay) merge formulas, which agree with the one-run values to rounding (relative
/// differences of order 1e-15 for means and standard deviations).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Summary {
    chunk_size: u64,
    chunks: Vec<ChunkSummary>,
    /// The run this summary belongs to (`None` in summaries written before keys existed).
    #[cfg_attr(feature = "serde", serde(default))]
    key: Option<RunKey>,
}

/// Refuses to merge shards of different runs: another seed, another configuration, or a
/// keyed shard with one written before keys existed. `names`: the parameter names of the
/// seed, the configuration and the key (`summary.key.*` or `risk.key.*`).
pub(crate) fn check_keys(a: Option<RunKey>, b: Option<RunKey>, names: [&'static str; 3]) -> Result<()> {
    match (a, b) {
        (Some(a), Some(b)) if a.seed != b.seed => Err(Error::InvalidSetting {
            name: names[0],
            value: format!("{} (this shard: {})", b.seed, a.seed),
            reason: "shards of runs with different seeds do not merge",
        }),
        (Some(a), Some(b)) if a.configuration != b.configuration => Err(Error::InvalidSetting {
            name: names[1],
            value: format!("{:#018x} (this shard: {:#018x})", b.configuration, a.configuration),
            reason: "shards of runs with different scenarios, coefficient models or V_H samplers do not merge",
        }),
        (Some(_), None) | (None, Some(_)) => Err(Error::InvalidSetting {
            name: names[2],
            value: "absent on one side".into(),
            reason: "a shard without a run key (written by an older version) merges only with another without one",
        }),
        _ => Ok(()),
    }
}

impl Summary {
    pub(crate) fn new(chunk_size: u64, key: RunKey) -> Self {
        Self {
            chunk_size,
            chunks: Vec::new(),
            key: Some(key),
        }
    }

    /// The run this summary belongs to: its seed and configuration digest ([`RunKey`]).
    pub fn key(&self) -> Option<RunKey> {
        self.key
    }

    pub(crate) fn push_chunk(&mut self, c: ChunkSummary) {
        self.chunks.push(c);
    }

    /// Reduction chunk size C, flights.
    pub fn chunk_size(&self) -> u64 {
        self.chunk_size
    }
    /// The chunk summaries in index order.
    pub fn chunks(&self) -> &[ChunkSummary] {
        &self.chunks
    }
    /// Flight indices covered (empty range for an empty summary).
    pub fn range(&self) -> Range<u64> {
        match (self.chunks.first(), self.chunks.last()) {
            (Some(a), Some(b)) => a.start..b.end,
            _ => 0..0,
        }
    }

    /// Appends the summary of the next shard. Errors unless `next` starts where `self` ends
    /// and both use the same chunk size.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `summary.chunk_size`
    /// (different chunk sizes) or `summary.range.start` (`next` does not start where `self`
    /// ends).
    pub fn merge(mut self, next: Summary) -> Result<Summary> {
        check_keys(
            self.key,
            next.key,
            ["summary.key.seed", "summary.key.configuration", "summary.key"],
        )?;
        if next.chunk_size != self.chunk_size {
            return Err(Error::InvalidParameter {
                name: "summary.chunk_size",
                value: next.chunk_size as f64,
                reason: "shards must use the same chunk size",
            });
        }
        if self.chunks.is_empty() {
            return Ok(next);
        }
        if next.chunks.is_empty() {
            return Ok(self);
        }
        if next.range().start != self.range().end {
            return Err(Error::InvalidParameter {
                name: "summary.range.start",
                value: next.range().start as f64,
                reason: "shards must be contiguous: the next shard must start where this one ends",
            });
        }
        let mut rest = next.chunks.into_iter();
        let last = self.chunks.last_mut().expect("non-empty");
        let first = rest.next().expect("non-empty");
        if !last.end.is_multiple_of(self.chunk_size) {
            // The boundary splits a chunk: combine its two pieces.
            last.end = first.end;
            last.tally.add(&first.tally);
            last.moments = last.moments.merge(&first.moments);
            last.contact_moments = last.contact_moments.merge(&first.contact_moments);
        } else {
            self.chunks.push(first);
        }
        self.chunks.extend(rest);
        Ok(self)
    }

    /// Folds the chunks in index order into the counts and the ground landings' moments.
    pub fn moments(&self) -> (Tally, QuantityMoments) {
        let mut tally = Tally::default();
        let mut m = QuantityMoments::default();
        for c in &self.chunks {
            tally.add(&c.tally);
            m = m.merge(&c.moments);
        }
        (tally, m)
    }

    /// Folds the building contacts' moments in index order.
    pub fn contact_moments(&self) -> QuantityMoments {
        self.chunks
            .iter()
            .fold(QuantityMoments::default(), |m, c| m.merge(&c.contact_moments))
    }

    /// Finished statistics (mean, std, standard error, skewness, kurtosis, COV, min, max).
    pub fn totals(&self) -> SummaryStats {
        let (tally, m) = self.moments();
        let contacts = (tally.building_contacts > 0).then(|| self.contact_moments().describe());
        SummaryStats::new(tally, contacts, m.describe())
    }
}
