//! Samplers: any engine or sequence, mapped into any space.
//!
//! A [`PointSource`] yields points of the unit cube [0, 1)^k. Every [`Engine`] is one, of
//! any dimension (k independent draws per point); a quasi-random sequence has a fixed k.
//! [`SpaceSampler`] feeds the points through [`Space::map_unit`], so uniform in R^n
//! bounds, angles, SO(3) (Shoemake) and compounds all come from the same two lines, and a
//! low-discrepancy sequence stays low-discrepancy in the space. [`AnySource`] selects the
//! source by name for the command line and for planners configured by name.
//! Cost: one `map_unit` per sample plus the source's own cost; no allocation per sample.

use super::{AnyEngine, Engine, EngineKind, Halton, Hammersley, Sobol};
use crate::space::Space;
use crate::{Error, Result};

named_choice! {
    /// Which point source: the typed choice behind a name (parsed with `FromStr`, error
    /// `sampler`; `uniform` is read as `random`).
    pub enum SamplerKind("sampler") {
        /// Independent draws from an engine.
        Random = "random" | "uniform",
        /// [`Halton`]
        Halton = "halton",
        /// [`Hammersley`]
        Hammersley = "hammersley",
        /// [`Sobol`]
        Sobol = "sobol",
    }
}

/// The names accepted by [`AnySource::new`] (those of [`SamplerKind`]).
pub const SAMPLER_NAMES: [&str; 4] = SamplerKind::NAMES;

/// A source of points in the unit cube.
pub trait PointSource {
    /// The fixed dimension of the points, or `None` when any dimension can be drawn.
    fn dim(&self) -> Option<usize>;

    /// Writes the next point (`out.len()` coordinates, each in [0, 1)).
    fn next_point(&mut self, out: &mut [f64]);
}

impl<E: Engine> PointSource for E {
    fn dim(&self) -> Option<usize> {
        None
    }

    #[inline]
    fn next_point(&mut self, out: &mut [f64]) {
        self.fill_units(out);
    }
}

/// Draws configurations of a space from a point source.
#[derive(Debug, Clone)]
pub struct SpaceSampler<S, P> {
    space: S,
    source: P,
    unit: Vec<f64>,
}

impl<S: Space, P: PointSource> SpaceSampler<S, P> {
    /// Samples `space` from `source`; errors when a fixed-dimension source does not match
    /// the space's [`Space::unit_dim`].
    pub fn new(space: S, source: P) -> Result<Self> {
        let k = space.unit_dim();
        if let Some(d) = source.dim() {
            if d != k {
                return Err(Error::invalid(
                    "sampler dimension",
                    d,
                    format!("{} needs {k} unit coordinates per sample", space.name()),
                ));
            }
        }
        Ok(SpaceSampler { space, source, unit: vec![0.0; k] })
    }

    /// Writes the next configuration (length `space.dim()`).
    #[inline]
    pub fn sample(&mut self, out: &mut [f64]) {
        self.source.next_point(&mut self.unit);
        self.space.map_unit(&self.unit, out);
    }

    /// `n` configurations, flat with stride `dim`.
    pub fn sample_n(&mut self, n: usize) -> Vec<f64> {
        let d = self.space.dim();
        let mut out = vec![0.0; n * d];
        for q in out.chunks_exact_mut(d) {
            self.sample(q);
        }
        out
    }

    /// The space being sampled.
    pub fn space(&self) -> &S {
        &self.space
    }
}

/// Options of [`AnySource::new`] beyond the names.
#[derive(Debug, Clone, Copy, Default)]
pub struct SourceOptions {
    /// Seed of the engine, and of the scramble of a scrambled sequence.
    pub seed: u64,
    /// First index of a Halton or Sobol sequence.
    pub start: u64,
    /// Randomise the sequence from the seed: Halton by random digit permutations, Hammersley
    /// by the same plus a Cranley–Patterson rotation of its first coordinate, Sobol by a
    /// linear matrix scramble and a digital shift. Off: the plain sequence, whatever the seed.
    pub scramble: bool,
    /// Seed of the scramble when it must differ from `seed` (`None`: `seed`). A planner that
    /// reuses a roadmap re-seeds its engine per query but keeps one scramble, so that the
    /// sequence continues where the last query left it.
    pub scramble_seed: Option<u64>,
    /// Number of points of a Hammersley set (it must be known in advance).
    pub n: u64,
}

/// Any point source, selected by name.
#[derive(Debug, Clone)]
pub enum AnySource {
    /// `random`: independent draws from an engine.
    Random(AnyEngine),
    /// `halton`
    Halton(Halton),
    /// `hammersley`
    Hammersley(Hammersley),
    /// `sobol`
    Sobol(Sobol),
}

impl AnySource {
    /// The source `sampler` (one of [`SAMPLER_NAMES`]) in `dim` dimensions; `rng` names the
    /// engine (one of [`super::ENGINE_NAMES`]) and is used by `random` only: the edges'
    /// form of [`AnySource::from_kinds`].
    pub fn new(sampler: &str, rng: &str, dim: usize, opts: SourceOptions) -> Result<Self> {
        Self::from_kinds(sampler.parse()?, rng.parse()?, dim, opts)
    }

    /// The source `sampler` in `dim` dimensions; the engine `rng` is used by `random` only.
    pub fn from_kinds(
        sampler: SamplerKind,
        rng: EngineKind,
        dim: usize,
        opts: SourceOptions,
    ) -> Result<Self> {
        if dim == 0 {
            return Err(Error::invalid("dim", dim, "need at least one dimension"));
        }
        let scramble_seed = opts.scramble_seed.unwrap_or(opts.seed);
        Ok(match sampler {
            SamplerKind::Random => AnySource::Random(AnyEngine::from_kind(rng, opts.seed)),
            SamplerKind::Halton => {
                let h = Halton::new(dim)?.with_start(opts.start);
                AnySource::Halton(if opts.scramble { h.scrambled(scramble_seed) } else { h })
            }
            SamplerKind::Hammersley => {
                let h = Hammersley::new(opts.n, dim)?;
                AnySource::Hammersley(if opts.scramble { h.scrambled(scramble_seed) } else { h })
            }
            SamplerKind::Sobol => {
                let s = Sobol::new(dim)?;
                let s = if opts.scramble { s.scrambled(scramble_seed) } else { s };
                AnySource::Sobol(s.with_start(opts.start))
            }
        })
    }

    /// A readable label, e.g. `random(lcg)` or `halton`.
    pub fn label(&self) -> String {
        match self {
            AnySource::Random(e) => format!("random({})", e.name()),
            AnySource::Halton(_) => "halton".into(),
            AnySource::Hammersley(_) => "hammersley".into(),
            AnySource::Sobol(_) => "sobol".into(),
        }
    }
}

impl PointSource for AnySource {
    fn dim(&self) -> Option<usize> {
        match self {
            AnySource::Random(_) => None,
            AnySource::Halton(h) => h.dim(),
            AnySource::Hammersley(h) => h.dim(),
            AnySource::Sobol(s) => s.dim(),
        }
    }

    #[inline]
    fn next_point(&mut self, out: &mut [f64]) {
        match self {
            AnySource::Random(e) => e.next_point(out),
            AnySource::Halton(h) => h.next_point(out),
            AnySource::Hammersley(h) => h.next_point(out),
            AnySource::Sobol(s) => s.next_point(out),
        }
    }
}
