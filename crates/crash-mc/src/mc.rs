//! Monte Carlo over the whole reconstruction.
//!
//! Determinism: the samples are cut into chunks of [`CHUNK`]; chunk c draws
//! from its own generator, `rand_xoshiro::Xoshiro256PlusPlus` seeded from
//! the seed (SplitMix64, as `seed_from_u64` does) and jumped ahead by
//! c · 2^128 draws (`jump_ce(c, 128)`: the xoshiro authors' jump, so chunks
//! never share a draw). Each chunk's statistics are computed on their own
//! and merged into the total in chunk order, in batches of a few chunks
//! per thread. The result depends on the seed and the number of samples,
//! never on the number of threads or on which thread ran which chunk.
//!
//! The pilot run ([`PILOT`] samples from the generator jumped by 2^192,
//! `long_jump`, disjoint from every chunk) fixes each output's histogram
//! range and moment shift before the run; it is not counted in the
//! statistics.
//!
//! Memory: one case per worker thread, cloned once (and three more copies
//! per chunk, for the samples drawn four at a time); the total's and one
//! batch's statistics ([`crate::stats::BINS`] counts per output each):
//! the same for 10⁸ samples as for 10⁶.

use crate::inputs::{InputSummary, Inputs};
use crate::model_error::{Draws, DrawsX4, ModelErrors};
use crate::outputs::{select, Output, Selection};
use crate::stats::{Block, Layout, OutputSummary, Pilot, Stats, BINS};
use crate::streams::Streams;
use crate::Error;
use crash_core::agreement::{priors_with_stated, AgreementOptions};
use crash_core::case::Case;
use crash_core::reconstruct::fast::{runouts_x4, Extras, Kernel, Quad, Skip};
use crash_core::reconstruct::{reconstruct_codes_into, Reconstruction};
use crash_core::spin::Runout;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Mutex;

/// Samples per chunk (each chunk has its own generator).
pub const CHUNK: u64 = 8192;
/// Samples of the pilot run that sets the histogram ranges.
pub const PILOT: u64 = 10_000;
/// Chunks per thread in one batch (merged before the next batch starts).
/// Each batch ends in a wait for its last chunk, in which rayon's idle
/// workers spin; 16 (a batch of 16 chunks' statistics, ≈ 3 MB a thread
/// with the default outputs) instead of 4 took a quarter of those waits
/// away: 2 threads' CPU time for 4 M samples 1.76–1.82 → 1.68–1.73 s, the
/// wall clock 0.93–0.96 → 0.87–0.92 s (docs/performance.md, eleventh
/// session). Public for the determinism test, which runs several batches.
pub const BATCH_PER_THREAD: usize = 16;

/// What to run.
#[derive(Clone, Debug)]
pub struct McOptions {
    pub samples: u64,
    pub seed: u64,
    /// Worker threads; `None`: one per core.
    pub threads: Option<usize>,
    /// Sample each branch's model-error prior with the inputs
    /// ([`crate::model_error`]); `false`: the stated inputs' spread only.
    pub model_error: bool,
    /// Which outputs to track (`--outputs`, `--all`; default: the paired
    /// outputs, impact speeds, ΔV, PDOF, energies, restitution).
    pub outputs: Selection,
}

/// The generator of chunk `chunk` of a run with `seed`.
pub fn chunk_rng(seed: u64, chunk: u64) -> Xoshiro256PlusPlus {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    rng.jump_ce(chunk, 128);
    rng
}

/// Stream `l` (0 to 3) of chunk `chunk` of a run of `seed`: the chunk's
/// samples are dealt to its four streams in turn (sample j of the chunk
/// draws from stream j mod 4, `crate::streams`), stream l being the
/// (4·chunk + l)-th jump of 2¹²⁸ draws from `seed_from_u64(seed)`
/// ([`chunk_rng`]`(seed, 4·chunk + l)`): no two streams of a run share a
/// draw.
pub fn stream_rng(seed: u64, chunk: u64, l: usize) -> Xoshiro256PlusPlus {
    chunk_rng(seed, 4 * chunk + l as u64)
}

/// The generator of the pilot run of `seed`.
pub fn pilot_rng(seed: u64) -> Xoshiro256PlusPlus {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    rng.long_jump();
    rng
}

/// Samples in chunk `chunk` of a run of `samples`.
pub fn chunk_len(chunk: u64, samples: u64) -> u64 {
    CHUNK.min(samples.saturating_sub(chunk * CHUNK))
}

/// Number of chunks of a run of `samples`.
pub fn chunks(samples: u64) -> u64 {
    samples.div_ceil(CHUNK)
}

/// The inputs, the outputs and the layout of the statistics of a run.
#[derive(Clone, Debug)]
pub struct Plan {
    pub inputs: Inputs,
    pub outputs: Vec<Output>,
    pub layout: Layout,
    /// The branches' priors when they are sampled, else `None`; without
    /// the crosswise residual's move when no tracked output reads it
    /// ([`ModelErrors::without_residual`]).
    pub model_errors: Option<ModelErrors>,
    /// The fast path compiled for the case, when it supports its shape
    /// (`crash_core::reconstruct::fast`); else every sample is
    /// reconstructed in full.
    pub kernel: Option<Kernel>,
    /// Four samples at a time in the kernel's lanes
    /// (`Kernel::lanes_x4`, `Kernel::reconstruct_x4_into`): on by default
    /// where the build has AVX ([`Plan::FOUR_LANE_KERNEL`]); the tests
    /// turn it on in any build (the values are the same either way).
    pub four_lanes: bool,
}

impl Plan {
    /// Check the inputs and the output names, and run the pilot (the
    /// options' seed, model error and outputs; samples and threads are
    /// the run's).
    pub fn new(case: &Case, options: &McOptions) -> Result<Plan, Error> {
        let seed = options.seed;
        let inputs = Inputs::new(case)?;
        let outputs = select(case.units, &options.outputs)?;
        let model_errors = options.model_error.then(|| {
            let errors = ModelErrors::new(&priors_with_stated(case));
            // No tracked output reads the crosswise residual: leave it.
            let residual = reads(case, &outputs, |r| {
                r.damage.vehicles[0].crosswise_residual = Some(0.0);
                r.damage.vehicles[1].crosswise_residual = Some(0.0);
            });
            if residual {
                errors
            } else {
                errors.without_residual()
            }
        });
        let targets: Vec<_> = inputs.list.iter().map(|i| i.uncertain.target).collect();
        let kernel = Kernel::new(case, &targets)
            .ok()
            .map(|k| k.skipping(skip(case, &outputs)));
        let mut pilot = Pilot::new(outputs.len());
        let mut work = case.clone();
        work.options.agreement = AgreementOptions::off();
        let mut rng = pilot_rng(seed);
        let mut rec = Reconstruction::blank(case.mode);
        for _ in 0..PILOT {
            sample(
                &inputs,
                kernel.as_ref(),
                &outputs,
                model_errors.as_ref(),
                &mut rng,
                &mut work,
                &mut rec,
            );
            pilot.push(&outputs, &rec);
        }
        let layout = pilot.layout();
        Ok(Plan {
            inputs,
            outputs,
            layout,
            model_errors,
            kernel,
            four_lanes: Plan::FOUR_LANE_KERNEL,
        })
    }

    /// One sample, as the run draws it: the inputs into `case`, the
    /// reconstruction into `rec`, then the model errors (the benchmark's
    /// and the tests' way into the per-sample path).
    pub fn sample_into(&self, rng: &mut Xoshiro256PlusPlus, case: &mut Case, rec: &mut Reconstruction) {
        self.sample(rng, case, rec);
    }

    #[inline]
    fn sample(&self, rng: &mut Xoshiro256PlusPlus, case: &mut Case, rec: &mut Reconstruction) {
        sample(
            &self.inputs,
            self.kernel.as_ref(),
            &self.outputs,
            self.model_errors.as_ref(),
            rng,
            case,
            rec,
        );
    }

    /// Empty statistics for this plan.
    pub fn stats(&self) -> Stats {
        Stats::new(self.outputs.len())
    }

    /// Run chunk `chunk` of a run of `samples` with `seed` on `case` (a
    /// worker's copy), adding to `stats`. The per-sample path: draw, write
    /// in place, reconstruct into one reused result (its warnings' storage
    /// kept; by the kernel where it can), move by the model error, read
    /// the tracked outputs (the default ones in straight-line code, others
    /// from one copy of the result's fields: `Block::gather`) into a block
    /// of [`BLOCK`](crate::stats::BLOCK) samples; each full
    /// block is accumulated output by output.
    pub fn run_chunk(&self, seed: u64, chunk: u64, samples: u64, case: &mut Case, stats: &mut Stats) {
        let g: [Xoshiro256PlusPlus; 4] = std::array::from_fn(|l| stream_rng(seed, chunk, l));
        let streams = Streams::new([&g[0], &g[1], &g[2], &g[3]]);
        self.run_chunk_with(streams, chunk_len(chunk, samples), case, stats);
    }

    /// [`Plan::run_chunk`] with the chunk's generator given (`chunk_rng`'s,
    /// or the previous chunk's jumped once: the same state) and its length.
    ///
    /// With the kernel, four samples at a time: drawn in the order of one
    /// at a time (the first's inputs and model errors, then the second's,
    /// and so on, each into its own copy of the case), each vehicle's four
    /// run-outs solved in one call in SIMD lanes (`fast::runouts_x4`, each
    /// the scalar solve's bits), then each sample reconstructed and
    /// recorded in turn as alone. The rounds of a run-out are a chain of
    /// dependent divisions and a square root; four chains in flight keep
    /// the core busier than two (9 % less time, docs/performance.md). The last samples of a
    /// chunk that do not fill a group of four, a case without the kernel
    /// or with a vehicle without a run-out, go one at a time.
    pub fn run_chunk_with(&self, mut streams: Streams, len: u64, case: &mut Case, stats: &mut Stats) {
        // No sample's pairs are judged: its warnings are read only as codes
        // of samples with no value, and the check's message would cost more
        // than the reconstruction (crash_core::agreement).
        case.options.agreement = AgreementOptions::off();
        let mut rec = Reconstruction::blank(case.mode);
        let mut block = Block::for_outputs(&self.outputs);
        // The default outputs, read in straight-line code: a group of four
        // can go from the kernel's lanes to the block.
        let straight = block.reads_default();
        let mut quad = Quad::default();
        let errors = self.model_errors.as_ref();
        let [mut b, mut c, mut d] = [case.clone(), case.clone(), case.clone()];
        // The four samples' reconstructions of the kernel's lanes.
        let mut recs = [0; 3].map(|_| Reconstruction::blank(case.mode));
        // Each sample's model-error draws: drawn in place by the scalar
        // generators, else copied out of `lane_draws` (`spread`).
        let mut draws = [Draws::default(), Draws::default(), Draws::default(), Draws::default()];
        // The same four in lanes, which the lanes' path reads; drawn there
        // in lanes, each sample's `Draws` taken from them only when a
        // sample goes the written way.
        let mut lane_draws = DrawsX4::default();
        let sampled = errors.is_some();
        // Without AVX2 the four streams as four scalar generators, each
        // sample drawn alone from its own: the same draws (tests/streams.rs)
        // for fewer instructions than `u64x4` in two SSE2 registers.
        let mut scalar: Option<[Xoshiro256PlusPlus; 4]> =
            (!Self::LANE_DRAWS).then(|| std::array::from_fn(|l| streams.lane(l)));
        let mut left = len;
        while left > 0 {
            // Four samples drawn at once, sample l from stream l; the last
            // group of a chunk whose length is not a multiple of four keeps
            // only its first `left` samples.
            let taken = left.min(4) as usize;
            left -= taken as u64;
            {
                let [da, db, dc, dd] = &mut draws;
                let four = [&mut *case, &mut b, &mut c, &mut d];
                match scalar.as_mut() {
                    Some(g) => {
                        for ((g, case), draws) in g.iter_mut().zip(four).zip([&mut *da, &mut *db, &mut *dc, &mut *dd]) {
                            self.inputs.sample_with_draws_into(g, case, sampled.then_some(draws));
                        }
                        if sampled && self.four_lanes {
                            lane_draws = DrawsX4::from_samples([&*da, &*db, &*dc, &*dd]);
                        }
                    }
                    None => {
                        self.inputs
                            .sample_with_draws_x4(&mut streams, four, sampled.then_some(&mut lane_draws));
                    }
                }
            }
            // Each sample's draws from the lanes, for the written way.
            let spread = |draws: &mut [Draws; 4]| {
                if sampled && scalar.is_none() {
                    *draws = std::array::from_fn(|k| lane_draws.lane(k));
                }
            };
            let cases = [&*case, &b, &c, &d];
            let runouts = if taken == 4 && self.kernel.is_some() {
                runouts_x4(cases)
            } else {
                None
            };
            match (runouts, self.kernel.as_ref()) {
                (Some(runouts), Some(kernel)) if self.four_lanes => {
                    // The common case: all four in lanes to the block,
                    // no result written.
                    if straight
                        && kernel.lanes_x4_into(cases, runouts, &mut quad)
                        && errors.is_none_or(|m| m.apply_x4(&lane_draws, &mut quad))
                        && block.put_x4(&quad)
                    {
                        if block.is_full() {
                            stats.push_block(&self.layout, &mut block);
                        }
                        continue;
                    }
                    spread(&mut draws);
                    let [rb, rc, rd] = &mut recs;
                    let all = [&mut rec, rb, rc, rd];
                    let fast = kernel.reconstruct_x4_into(cases, runouts, all);
                    let [rb, rc, rd] = &mut recs;
                    for (k, r) in [&mut rec, rb, rc, rd].into_iter().enumerate() {
                        let draws = sampled.then_some(&draws[k]);
                        self.finish(cases[k], fast[k], draws, r, &mut block, stats);
                    }
                }
                (runouts, _) => {
                    spread(&mut draws);
                    for (k, s) in cases.into_iter().enumerate().take(taken) {
                        let given = runouts.map(|r| r[k]);
                        self.record(s, given, sampled.then_some(&draws[k]), &mut rec, &mut block, stats);
                    }
                }
            }
        }
        stats.push_block(&self.layout, &mut block);
    }

    /// Whether `crash mc` reconstructs four samples at once in the kernel's
    /// lanes (`Kernel::reconstruct_x4_into`): where the build has AVX, so that
    /// an `f64x4` is one register (the x86-64-v3 build: −17 % CPU time). In
    /// the portable build, two SSE2 registers a value, the lanes were 4 %
    /// slower than the scalar kernel sample by sample; it keeps that. The
    /// values are the same bit for bit either way (`kernel_oracle.rs`).
    const FOUR_LANE_KERNEL: bool = cfg!(target_feature = "avx");

    /// Whether a chunk's four streams step together in `u64x4` lanes
    /// (`Inputs::sample_with_draws_x4`): where the build has AVX2's 256-bit
    /// integer operations (the x86-64-v3 build). Elsewhere each stream is a
    /// scalar generator and each sample is drawn alone from its own: the
    /// same draws, bit for bit.
    const LANE_DRAWS: bool = cfg!(target_feature = "avx2");

    /// One drawn sample of a chunk: reconstruct into `rec` (by the kernel
    /// where it can, with the run-outs' solutions when given), move by the
    /// model error `draws`, add to `block` (and the block to `stats` when
    /// full).
    #[inline]
    fn record(
        &self,
        case: &Case,
        runouts: Option<[Option<Runout>; 2]>,
        draws: Option<&Draws>,
        rec: &mut Reconstruction,
        block: &mut Block,
        stats: &mut Stats,
    ) {
        let fast = self.kernel.as_ref().and_then(|k| match runouts {
            Some(r) => k.reconstruct_with_runouts_into(case, r, rec),
            None => k.reconstruct_into(case, rec),
        });
        self.finish(case, fast, draws, rec, block, stats);
    }

    /// The rest of [`Plan::record`] once the kernel has run (`fast`: its
    /// extras, `None` where it had no value): the full reconstruction
    /// where needed, the model error, the block and the statistics.
    #[inline]
    fn finish(
        &self,
        case: &Case,
        fast: Option<Extras>,
        draws: Option<&Draws>,
        rec: &mut Reconstruction,
        block: &mut Block,
        stats: &mut Stats,
    ) {
        let errors = self.model_errors.as_ref();
        if fast.is_none() {
            reconstruct_codes_into(case, rec);
        }
        if let (Some(m), Some(z)) = (errors, draws) {
            m.apply_with_trig(z, rec, fast.as_ref().map(|e| &e.damage_direction_trig));
        }
        if !block.gather(&self.outputs, rec) {
            if fast.is_some() {
                // The kernel raises no warnings, and a missing output's
                // are counted: this sample in full.
                reconstruct_codes_into(case, rec);
                if let (Some(m), Some(z)) = (errors, draws) {
                    m.apply(z, rec);
                }
                block.gather(&self.outputs, rec);
            }
            stats.mark_missing(block, &self.outputs, rec);
        }
        block.advance();
        if block.is_full() {
            stats.push_block(&self.layout, block);
        }
    }

    /// The result of the total statistics.
    pub fn result(&self, total: &Stats, options: &McOptions) -> MonteCarlo {
        MonteCarlo {
            samples: total.samples(),
            seed: options.seed,
            chunk: CHUNK,
            pilot: PILOT,
            bins: BINS,
            generator: "rand_xoshiro::Xoshiro256PlusPlus; sample j of chunk c from stream 4c + (j mod 4) = seed_from_u64(seed) jumped by (4c + j mod 4)·2^128",
            percentile_note: format!(
                "percentiles from {BINS}-bin histograms over ranges set by a {PILOT}-sample pilot run, \
                 linear within a bin: each is within one bin width of the sample percentile \
                 (`error` gives the bound; wider where a percentile falls outside the histogram)"
            ),
            spread: if self.model_errors.is_some() {
                "inputs and model error"
            } else {
                "inputs only"
            },
            inputs: self.inputs.summaries(),
            outputs: total.summary(&self.layout, &self.outputs),
        }
    }
}

/// One sample: draw the inputs into `case`, reconstruct into `rec`, then
/// (when sampled) draw and apply the branches' model errors.
///
/// The reconstruction is the kernel's when it has every value and every
/// tracked output has one (its values are the full reconstruction's, bit
/// for bit, but it raises no warnings, and the statistics read the
/// warnings of a sample with an output missing); else the full one.
fn sample(
    inputs: &Inputs,
    kernel: Option<&Kernel>,
    outputs: &[Output],
    model_errors: Option<&ModelErrors>,
    rng: &mut Xoshiro256PlusPlus,
    case: &mut Case,
    rec: &mut Reconstruction,
) {
    inputs.sample_into(rng, case);
    let fast = kernel
        .and_then(|k| k.reconstruct_into(case, rec))
        .filter(|_| outputs.iter().all(|o| o.get(rec).is_some()));
    if fast.is_none() {
        reconstruct_codes_into(case, rec);
    }
    if let Some(m) = model_errors {
        m.apply_with_trig(
            &ModelErrors::draw(rng),
            rec,
            fast.as_ref().map(|e| &e.damage_direction_trig),
        );
    }
}

/// What the kernel may leave out: the outputs that no tracked output
/// reads (found by probing the getters with a result holding only them).
fn skip(case: &Case, outputs: &[Output]) -> Skip {
    Skip {
        closing_directions: !reads(case, outputs, |r| {
            r.site.closing_direction = Some(0.0);
            r.damage.closing_direction = Some(0.0);
        }),
        common_velocity_check: !reads(case, outputs, |r| r.site.common_velocity_check = Some(0.0)),
    }
}

/// Whether a tracked output reads what `set` writes (probed on a result
/// holding only that).
fn reads(case: &Case, outputs: &[Output], set: fn(&mut Reconstruction)) -> bool {
    let mut probe = Reconstruction::blank(case.mode);
    set(&mut probe);
    outputs.iter().any(|o| o.get(&probe).is_some())
}

/// The result of a Monte Carlo run, in case units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MonteCarlo {
    pub samples: u64,
    pub seed: u64,
    /// Samples per chunk (one generator each).
    pub chunk: u64,
    /// Samples of the pilot run (not counted).
    pub pilot: u64,
    /// Bins per histogram.
    pub bins: usize,
    pub generator: &'static str,
    pub percentile_note: String,
    /// What the spread stands for: "inputs and model error" (the
    /// branches' priors sampled with the inputs) or "inputs only".
    pub spread: &'static str,
    pub inputs: Vec<InputSummary>,
    pub outputs: Vec<OutputSummary>,
}

impl MonteCarlo {
    /// The output named `name` (`vehicle[1].impact_speed`).
    pub fn output(&self, name: &str) -> Option<&OutputSummary> {
        self.outputs.iter().find(|o| o.name == name)
    }
}

/// Run a Monte Carlo analysis of the case's uncertain inputs.
pub fn run(case: &Case, options: &McOptions) -> Result<MonteCarlo, Error> {
    run_with_progress(case, options, &mut |_| {})
}

/// [`run`], calling `progress(samples done)` after every batch (on the
/// calling thread).
pub fn run_with_progress(case: &Case, options: &McOptions, progress: &mut dyn FnMut(u64)) -> Result<MonteCarlo, Error> {
    if options.samples == 0 {
        return Err(Error::NoSamples);
    }
    let threads = match options.threads {
        Some(0) => return Err(Error::NoThreads),
        Some(t) => t,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let plan = Plan::new(case, options)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("crash-mc-{i}"))
        .build()
        .map_err(|e| Error::ThreadPool(e.to_string()))?;
    // One case per worker thread, cloned once.
    let workers: Vec<Mutex<Case>> = (0..threads).map(|_| Mutex::new(case.clone())).collect();
    let batch = BATCH_PER_THREAD * threads;
    let mut slots: Vec<Stats> = (0..batch).map(|_| plan.stats()).collect();
    let mut total = plan.stats();
    let n = options.samples;
    let nchunks = chunks(n);
    // The chunks' four streams in order, each one jump (2^128 draws) past
    // the last: `stream_rng(seed, c, l)` without its jump polynomial of
    // 4c + l per stream.
    let mut next_rng = chunk_rng(options.seed, 0);
    let mut rngs: Vec<Streams> = Vec::with_capacity(batch);
    let mut first = 0u64;
    while first < nchunks {
        let m = (nchunks - first).min(batch as u64) as usize;
        rngs.clear();
        for _ in 0..m {
            let g: [Xoshiro256PlusPlus; 4] = std::array::from_fn(|_| {
                let g = next_rng.clone();
                next_rng.jump();
                g
            });
            rngs.push(Streams::new([&g[0], &g[1], &g[2], &g[3]]));
        }
        pool.install(|| {
            slots[..m]
                .par_iter_mut()
                .zip(rngs.par_iter())
                .enumerate()
                .for_each(|(j, (slot, rng))| {
                    let worker = rayon::current_thread_index().unwrap_or(0) % threads;
                    let mut case = workers[worker].lock().unwrap_or_else(|e| e.into_inner());
                    slot.reset();
                    let len = chunk_len(first + j as u64, n);
                    plan.run_chunk_with(rng.clone(), len, &mut case, slot);
                })
        });
        // Chunk order: the same sums whatever thread ran which chunk.
        for slot in &slots[..m] {
            total.merge(slot);
        }
        first += m as u64;
        progress((first * CHUNK).min(n));
    }
    Ok(plan.result(&total, options))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_core::Rng;

    #[test]
    fn chunk_generators_are_jumps() {
        // jump_ce(c, 128) must equal c plain jumps (2^128 draws each).
        let mut a = Xoshiro256PlusPlus::seed_from_u64(7);
        for _ in 0..3 {
            a.jump();
        }
        let mut b = chunk_rng(7, 3);
        for _ in 0..4 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
    }

    #[test]
    fn chunk_lengths_cover_the_samples() {
        let n = 3 * CHUNK + 5;
        assert_eq!(chunks(n), 4);
        assert_eq!((0..chunks(n)).map(|c| chunk_len(c, n)).sum::<u64>(), n);
        assert_eq!(chunk_len(3, n), 5);
    }
}
