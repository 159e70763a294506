//! Streaming statistics of the outputs, in constant memory whatever the
//! number of samples.
//!
//! Per output: the count, the sums of (x − s) and (x − s)² with a shift s
//! fixed by the pilot run (the pilot mean, so that the variance loses no
//! digits to cancellation), the exact minimum and maximum, a histogram of
//! [`BINS`] equal bins over a range fixed by the pilot run (the pilot's
//! range widened by a quarter of itself on each side) with counts below
//! and above it, and for the samples with no value, counts by the set of
//! warning codes present in those samples.
//!
//! Percentiles are read from the histogram, linearly within a bin: each is
//! within one bin width of the sample percentile. One that falls below or
//! above the histogram's range is interpolated between the range's end and
//! the exact minimum or maximum, and its error bound is that whole gap.
//!
//! [`Stats::merge`] adds the sums in the order it is called: merging chunk
//! results in chunk order gives the same bits whatever the number of
//! threads that produced them.

use crate::outputs::{Output, DEFAULT_LEN};
use crash_core::reconstruct::Reconstruction;
use crash_core::warning::Warning;
use serde::Serialize;
use wide::bytemuck::cast;
use wide::{f64x2, i64x2};

/// Bins of each output's histogram.
pub const BINS: usize = 512;
/// The percentiles reported, in per cent.
pub const PERCENTILES: [f64; 5] = [2.5, 5.0, 50.0, 95.0, 97.5];
/// Warning codes told apart in the reasons for a missing value; beyond
/// these, a sample's further codes count as "other warnings".
const MAX_CODES: usize = 63;
const OTHER_BIT: u64 = 1 << 63;
/// The name of the reason bit for codes beyond [`MAX_CODES`].
pub const OTHER_CODES: &str = "other_warnings";
/// The pseudo-code for a value that is NaN or infinite.
pub const NON_FINITE: &str = "non_finite_value";

/// One output's accumulators.
#[derive(Clone, Debug, PartialEq)]
struct Acc {
    n: u64,
    sum: f64,
    sum2: f64,
    min: f64,
    max: f64,
    non_finite: u64,
    /// Samples with no value: (set of warning codes as bits of `codes`, samples).
    missing: Vec<(u64, u64)>,
}

impl Acc {
    fn new() -> Acc {
        Acc {
            n: 0,
            sum: 0.0,
            sum2: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            non_finite: 0,
            missing: Vec::with_capacity(4),
        }
    }

    fn reset(&mut self) {
        self.n = 0;
        self.sum = 0.0;
        self.sum2 = 0.0;
        self.min = f64::INFINITY;
        self.max = f64::NEG_INFINITY;
        self.non_finite = 0;
        self.missing.clear();
    }
}

/// One output's histogram range and moment shift.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Slot {
    shift: f64,
    lo: f64,
    /// Bin width; 0 when the pilot saw no value (no histogram).
    width: f64,
    /// 1/width; 0 without a histogram (every value then lands in row slot
    /// 1, which is never read).
    inv_width: f64,
}

/// Counts per output: below the range, the `BINS` bins, at or above the range.
const ROW: usize = BINS + 2;

/// A slot index masked by this (k & SLOT_MASK = k, as every slot is
/// below ROW ≤ 1024) is one the compiler knows to be below 1024, so that
/// a group's histogram rows, [`span`] counts from its first, need no
/// bounds check a count.
const SLOT_MASK: usize = 1023;

/// The counts [`add_lanes`] may index from the first row of `n` outputs:
/// the `n` rows and, past the last, [`PADDING`] ([`Stats::hist`] ends with
/// that much, never counted in).
const fn span(n: usize) -> usize {
    (n - 1) * ROW + SLOT_MASK + 1
}

/// What a masked slot of the last output may index past its row.
const PADDING: usize = SLOT_MASK + 1 - ROW;

/// The histogram ranges and the moment shifts, fixed by the pilot run (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    slots: Vec<Slot>,
}

impl Layout {
    /// Number of outputs.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Bin width (SI) of output `k`, `None` when it has no histogram.
    pub fn bin_width(&self, k: usize) -> Option<f64> {
        Some(self.slots[k].width).filter(|w| *w > 0.0)
    }
}

/// What the pilot run records: count, sum, minimum, maximum per output.
#[derive(Clone, Debug)]
pub struct Pilot {
    n: Vec<u64>,
    sum: Vec<f64>,
    min: Vec<f64>,
    max: Vec<f64>,
}

impl Pilot {
    pub fn new(outputs: usize) -> Pilot {
        Pilot {
            n: vec![0; outputs],
            sum: vec![0.0; outputs],
            min: vec![f64::INFINITY; outputs],
            max: vec![f64::NEG_INFINITY; outputs],
        }
    }

    pub fn push(&mut self, outputs: &[Output], rec: &Reconstruction) {
        for (k, out) in outputs.iter().enumerate() {
            if let Some(x) = out.get(rec).filter(|x| x.is_finite()) {
                self.n[k] += 1;
                self.sum[k] += x;
                self.min[k] = self.min[k].min(x);
                self.max[k] = self.max[k].max(x);
            }
        }
    }

    /// Shifts and histogram ranges: the pilot's range widened by a quarter
    /// on each side, in [`BINS`] bins; a constant output gets a range of
    /// ±1e-6 of its magnitude (±1e-12 at 0).
    pub fn layout(&self) -> Layout {
        let k = self.n.len();
        let empty = Slot {
            shift: 0.0,
            lo: 0.0,
            width: 0.0,
            inv_width: 0.0,
        };
        let mut layout = Layout { slots: vec![empty; k] };
        for (j, slot) in layout.slots.iter_mut().enumerate() {
            if self.n[j] == 0 {
                continue;
            }
            let (min, max) = (self.min[j], self.max[j]);
            slot.shift = self.sum[j] / self.n[j] as f64;
            let range = max - min;
            let scale = min.abs().max(max.abs());
            let (lo, hi) = if range <= 1e-9 * scale || range <= 0.0 {
                let half = (1e-6 * scale).max(1e-12);
                (min - half, max + half)
            } else {
                (min - 0.25 * range, max + 0.25 * range)
            };
            slot.lo = lo;
            slot.width = (hi - lo) / BINS as f64;
            slot.inv_width = BINS as f64 / (hi - lo);
        }
        layout
    }
}

/// Samples a [`Block`] holds (one bit each in a `u64`).
pub const BLOCK: usize = 64;

/// Outputs whose statistics [`Stats::push_block`] accumulates together,
/// one per lane: each lane's sums in sample order, so the same bits as one
/// output at a time.
pub const LANES: usize = 4;

/// One sample's values of the [`LANES`] outputs of a group.
type Lanes = [f64; LANES];

/// The tracked outputs of up to [`BLOCK`] samples in groups of [`LANES`]
/// outputs (structure of arrays), for [`Stats::push_block`]: a group's
/// values sample after sample in one run of memory, which the statistics
/// then walk without a getter call or an `Option` per value.
#[derive(Clone, Debug)]
pub struct Block {
    len: usize,
    /// Output k = LANES · g + l of sample j at `values[g · BLOCK + j][l]`
    /// (NaN where missing; the lanes past the last output hold 0).
    values: Vec<Lanes>,
    /// Output k's samples with no value: bit j.
    missing: Vec<u64>,
    /// Sample j's warning codes, where it has an output missing.
    masks: [u64; BLOCK],
    /// The outputs are the default selection's, read by
    /// `outputs::read_default` in straight-line code.
    default: bool,
}

impl Block {
    /// An empty block for `outputs` outputs.
    pub fn new(outputs: usize) -> Block {
        Block {
            len: 0,
            values: vec![[0.0; LANES]; outputs.div_ceil(LANES) * BLOCK],
            missing: vec![0; outputs],
            masks: [0; BLOCK],
            default: false,
        }
    }

    /// An empty block for `outputs`: [`Block::new`], with the default
    /// selection's outputs read in straight-line code (the same values:
    /// [`crate::outputs::reads_default`]).
    pub fn for_outputs(outputs: &[Output]) -> Block {
        Block {
            default: crate::outputs::reads_default(outputs),
            ..Block::new(outputs.len())
        }
    }

    /// Samples held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// No samples held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Full: push it before the next sample.
    pub fn is_full(&self) -> bool {
        self.len == BLOCK
    }

    /// Write the outputs of `rec` as the next sample's (a later call for
    /// the same sample overwrites them); `false` when one has no value (then
    /// [`Stats::mark_missing`] before [`Block::advance`]).
    #[inline]
    pub fn gather(&mut self, outputs: &[Output], rec: &Reconstruction) -> bool {
        let j = self.len;
        let mut all = true;
        if self.default && outputs.len() == DEFAULT_LEN {
            const GROUPS: usize = DEFAULT_LEN.div_ceil(LANES);
            let values: &mut [Lanes; GROUPS * BLOCK] = (&mut self.values[..]).try_into().expect("the default outputs");
            assert!(j < BLOCK, "a full block is pushed before the next sample");
            // A missing value (rare: the kernel's samples have them all)
            // out of line, so that a present one is a test, a load and a
            // store.
            let mut complete = true;
            crate::outputs::read_default(rec, |k, x| {
                values[(k / LANES) * BLOCK + j][k % LANES] = match x {
                    Some(x) => x,
                    None => missing(&mut complete),
                };
            });
            return complete;
        }
        // Another selection: the result's fields copied once, each output
        // read from them (or through its getter).
        let fields = crate::outputs::Fields::of(rec);
        for (group, values) in outputs.chunks(LANES).zip(self.values.chunks_exact_mut(BLOCK)) {
            for (x, out) in values[j].iter_mut().zip(group) {
                *x = match out.read_from(&fields, rec) {
                    Some(x) => x,
                    None => missing(&mut all),
                };
            }
        }
        all
    }

    /// Four complete samples' default outputs from the kernel's lanes
    /// (`outputs::read_default_x4`) as the next four, each where
    /// [`Block::gather`] and [`Block::advance`] put it sample by sample;
    /// `false`, nothing put, where that has none. The block must read the
    /// default selection and have room for four.
    #[inline]
    pub fn put_x4(&mut self, q: &crash_core::reconstruct::fast::Quad) -> bool {
        let j = self.len;
        assert!(self.default && j + 4 <= BLOCK, "a default block with room for four");
        let values = &mut self.values;
        // A group's four outputs gathered, then put as four samples' rows
        // (a 4 × 4 transpose: whole rows stored, not single values).
        let mut group = [[0.0; 4]; LANES];
        let put = crate::outputs::read_default_x4(q, |k, x| {
            let (g, lane) = (k / LANES, k % LANES);
            group[lane] = x.to_array();
            if lane == LANES - 1 || k + 1 == DEFAULT_LEN {
                for l in 0..4 {
                    values[g * BLOCK + j + l] = std::array::from_fn(|o| group[o][l]);
                }
                group = [[0.0; 4]; LANES];
            }
        });
        if put {
            self.len += 4;
        }
        put
    }

    /// Whether the block reads the default selection in straight-line code.
    pub fn reads_default(&self) -> bool {
        self.default
    }

    /// The sample gathered last is complete: the next goes after it.
    #[inline]
    pub fn advance(&mut self) {
        self.len += 1;
    }

    /// Output k's value in sample j.
    #[inline]
    fn value(&self, k: usize, j: usize) -> f64 {
        self.values[(k / LANES) * BLOCK + j][k % LANES]
    }
}

/// [`Block::gather`]'s value for a missing output, NaN, noting that the
/// sample is not complete.
#[cold]
#[inline(never)]
fn missing(complete: &mut bool) -> f64 {
    *complete = false;
    f64::NAN
}

/// The statistics of some samples (a chunk, or all of them).
#[derive(Clone)]
pub struct Stats {
    samples: u64,
    accs: Vec<Acc>,
    /// [`ROW`] counts per output, output after output: below the range,
    /// the bins, above; then [`PADDING`] zeros, so that the last group's
    /// rows are [`span`] long too. An output's histogram is these counts
    /// plus its [`Stats::recent`].
    hist: Vec<u64>,
    /// The counts [`Stats::push_block`] adds, laid out as `hist`, in 16
    /// bits: a quarter of the cache lines of a block's increments (the 37
    /// default outputs' rows in 64-bit counts are 150 KB, far more than
    /// the L1 cache), added into `hist` before a bin could overflow.
    recent: Vec<u16>,
    /// Samples counted in `recent` since it was last added into `hist`
    /// (no bin of it holds more).
    recent_samples: u64,
    /// The warning codes seen in samples with a missing value, in order of
    /// first appearance.
    codes: Vec<&'static str>,
}

/// The counts as one histogram per output (`hist` plus `recent`, however
/// split between them).
impl PartialEq for Stats {
    fn eq(&self, other: &Stats) -> bool {
        self.samples == other.samples
            && self.accs == other.accs
            && self.codes == other.codes
            && self.counts().eq(other.counts())
    }
}

impl std::fmt::Debug for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Stats")
            .field("samples", &self.samples)
            .field("accs", &self.accs)
            .field("hist", &self.counts().collect::<Vec<_>>())
            .field("codes", &self.codes)
            .finish()
    }
}

impl Stats {
    /// Empty statistics of `outputs` outputs.
    pub fn new(outputs: usize) -> Stats {
        Stats {
            samples: 0,
            accs: (0..outputs).map(|_| Acc::new()).collect(),
            hist: vec![0; outputs * ROW + PADDING],
            recent: vec![0; outputs * ROW + PADDING],
            recent_samples: 0,
            codes: Vec::with_capacity(16),
        }
    }

    /// Back to empty, keeping the memory.
    pub fn reset(&mut self) {
        self.samples = 0;
        for a in &mut self.accs {
            a.reset();
        }
        self.hist.fill(0);
        self.recent.fill(0);
        self.recent_samples = 0;
        self.codes.clear();
    }

    /// Output k's [`ROW`] counts: below the range, the bins, above.
    fn row(&self, k: usize) -> Vec<u64> {
        let range = k * ROW..(k + 1) * ROW;
        self.hist[range.clone()]
            .iter()
            .zip(&self.recent[range])
            .map(|(&a, &b)| a + u64::from(b))
            .collect()
    }

    /// Every output's rows (and the padding), `hist` plus `recent`.
    fn counts(&self) -> impl Iterator<Item = u64> + '_ {
        self.hist.iter().zip(&self.recent).map(|(&a, &b)| a + u64::from(b))
    }

    /// Samples recorded.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Record one sample's result. Allocation-free except the first time a
    /// new set of warning codes is seen for an output with no value.
    #[inline]
    pub fn push(&mut self, layout: &Layout, outputs: &[Output], rec: &Reconstruction) {
        self.samples += 1;
        let Stats { accs, hist, codes, .. } = self;
        let mut mask: Option<u64> = None;
        for (((out, slot), a), row) in outputs
            .iter()
            .zip(&layout.slots)
            .zip(accs.iter_mut())
            .zip(hist.chunks_exact_mut(ROW))
        {
            match out.get(rec) {
                Some(x) => add_one(a, slot, row, x),
                None => {
                    let bits = *mask.get_or_insert_with(|| mask_of(codes, &rec.warnings));
                    add_count(&mut a.missing, bits, 1);
                }
            }
        }
    }

    /// Add `other` to these statistics. Floating-point sums depend on the
    /// order of merging; counts, minima, maxima and histograms do not.
    /// Record sample `block.len()`'s missing outputs: a bit per output
    /// without a value in `rec`, and the set of `rec`'s warning codes (the
    /// codes numbered in the order first seen, as [`Stats::push`] numbers
    /// them). Called for a sample whose [`Block::gather`] found one missing.
    pub fn mark_missing(&mut self, block: &mut Block, outputs: &[Output], rec: &Reconstruction) {
        let j = block.len;
        for (k, out) in outputs.iter().enumerate() {
            if out.get(rec).is_none() {
                block.missing[k] |= 1 << j;
            }
        }
        block.masks[j] = mask_of(&mut self.codes, &rec.warnings);
    }

    /// Add a block of samples, [`LANES`] outputs at a time: the same sums
    /// in the same order as [`Stats::push`] sample by sample, so the same
    /// bits; the block is emptied.
    pub fn push_block(&mut self, layout: &Layout, block: &mut Block) {
        let n = block.len;
        self.samples += n as u64;
        if self.recent_samples + n as u64 > u64::from(u16::MAX) {
            for (a, b) in self.hist.iter_mut().zip(&mut self.recent) {
                *a += u64::from(std::mem::take(b));
            }
            self.recent_samples = 0;
        }
        self.recent_samples += n as u64;
        // The block's counts go to `recent`.
        let Stats { accs, recent: hist, .. } = self;
        let outputs = layout.slots.len();
        for g in 0..outputs.div_ceil(LANES) {
            let ks = g * LANES..(g * LANES + LANES).min(outputs);
            let values = &block.values[g * BLOCK..g * BLOCK + n];
            if ks.len() == LANES && block.missing[ks.clone()].iter().all(|&m| m == 0) {
                // Where the build has AVX, the four outputs in f64x4
                // lanes, one 256-bit register an accumulator.
                #[cfg(target_feature = "avx")]
                {
                    let first = ks.start;
                    let accs: &mut [Acc; LANES] = (&mut accs[ks]).try_into().expect("four outputs");
                    let slots: &[Slot; LANES] = layout.slots[first..first + LANES].try_into().expect("four outputs");
                    add_lanes::<wide::f64x4, LANES>(accs, slots, &mut hist[first * ROW..], values, 0);
                }
                // Elsewhere two outputs at a time, each pair through the
                // whole block: its accumulators and constants fit the 16
                // SSE registers (all four in f64x4 lanes, two registers a
                // value, kept a dozen in stack slots).
                #[cfg(not(target_feature = "avx"))]
                for h in 0..LANES / 2 {
                    let first = ks.start + 2 * h;
                    let accs: &mut [Acc; 2] = (&mut accs[first..first + 2]).try_into().expect("two outputs");
                    let slots: &[Slot; 2] = layout.slots[first..first + 2].try_into().expect("two outputs");
                    add_lanes::<f64x2, 2>(accs, slots, &mut hist[first * ROW..], values, 2 * h);
                }
                continue;
            }
            // A partial group, or an output with a sample missing: output by output.
            for k in ks {
                let missing = block.missing[k];
                if missing == 0 {
                    let counts = (&mut hist[k * ROW..k * ROW + SLOT_MASK + 1])
                        .try_into()
                        .expect("SLOT_MASK + 1 counts");
                    add_column(&mut accs[k], &layout.slots[k], counts, values, k % LANES);
                    continue;
                }
                let (slot, a, row) = (&layout.slots[k], &mut accs[k], &mut hist[k * ROW..(k + 1) * ROW]);
                for j in 0..n {
                    if missing & (1 << j) != 0 {
                        add_count(&mut a.missing, block.masks[j], 1);
                    } else {
                        add_one(a, slot, row, block.value(k, j));
                    }
                }
                block.missing[k] = 0;
            }
        }
        block.len = 0;
    }

    pub fn merge(&mut self, other: &Stats) {
        self.samples += other.samples;
        for (a, b) in self.accs.iter_mut().zip(&other.accs) {
            a.n += b.n;
            a.sum += b.sum;
            a.sum2 += b.sum2;
            a.min = a.min.min(b.min);
            a.max = a.max.max(b.max);
            a.non_finite += b.non_finite;
        }
        for (a, b) in self.hist.iter_mut().zip(other.counts()) {
            *a += b;
        }
        let mut map = [0u64; 64];
        for (j, &code) in other.codes.iter().enumerate() {
            map[j] = code_bit(&mut self.codes, code);
        }
        map[63] = OTHER_BIT;
        for (mine, theirs) in self.accs.iter_mut().zip(&other.accs) {
            for &(bits, count) in &theirs.missing {
                let remapped = (0..64).filter(|j| bits & (1 << j) != 0).fold(0, |m, j| m | map[j]);
                add_count(&mut mine.missing, remapped, count);
            }
        }
    }

    /// The statistics of every output in case units.
    pub fn summary(&self, layout: &Layout, outputs: &[Output]) -> Vec<OutputSummary> {
        outputs
            .iter()
            .enumerate()
            .map(|(k, out)| self.output_summary(k, layout, out))
            .collect()
    }

    fn output_summary(&self, k: usize, layout: &Layout, out: &Output) -> OutputSummary {
        let m = &self.accs[k];
        let slot = &layout.slots[k];
        let f = out.factor;
        let total = self.samples;
        let share = |c: u64| if total == 0 { 0.0 } else { c as f64 / total as f64 };
        let n = m.n as f64;
        let (mean, sd) = if m.n == 0 {
            (None, None)
        } else {
            let mean = slot.shift + m.sum / n;
            let sd = if m.n > 1 {
                Some(((m.sum2 - m.sum * m.sum / n) / (n - 1.0)).max(0.0).sqrt() / f)
            } else {
                None
            };
            (Some(mean / f), sd)
        };
        let mut missing_reasons: Vec<MissingReason> = m
            .missing
            .iter()
            .map(|&(bits, count)| MissingReason {
                codes: self.codes_of(bits),
                count,
                share: share(count),
            })
            .collect();
        if m.non_finite > 0 {
            missing_reasons.push(MissingReason {
                codes: vec![NON_FINITE],
                count: m.non_finite,
                share: share(m.non_finite),
            });
        }
        // Stable: ties keep the order of first appearance.
        missing_reasons.sort_by_key(|r| std::cmp::Reverse(r.count));
        let missing = total - m.n;
        let row = self.row(k);
        let histogram = layout.bin_width(k).filter(|_| m.n > 0).map(|w| Histogram {
            lo: slot.lo / f,
            width: w / f,
            counts: row[1..=BINS].to_vec(),
            below: row[0],
            above: row[BINS + 1],
        });
        let percentiles = match (&histogram, m.n) {
            (Some(_), n) if n > 0 => PERCENTILES
                .iter()
                .map(|&p| self.percentile(k, &row, layout, p / 100.0, f, p))
                .collect(),
            _ => Vec::new(),
        };
        OutputSummary {
            name: out.name.clone(),
            vehicle: out.vehicle.map(|i| i + 1),
            key: out.key,
            group: out.group,
            label: out.label,
            equation: out.equation,
            unit: out.unit,
            count: m.n,
            missing,
            missing_share: share(missing),
            missing_reasons,
            mean,
            sd,
            standard_error: sd.map(|s| s / n.sqrt()),
            min: (m.n > 0).then(|| m.min / f),
            max: (m.n > 0).then(|| m.max / f),
            percentiles,
            histogram,
        }
    }

    fn codes_of(&self, bits: u64) -> Vec<&'static str> {
        let mut codes: Vec<&'static str> = (0..self.codes.len())
            .filter(|j| bits & (1 << j) != 0)
            .map(|j| self.codes[j])
            .collect();
        if bits & OTHER_BIT != 0 {
            codes.push(OTHER_CODES);
        }
        codes
    }

    /// The q-quantile (0 < q < 1) of output k, in case units, with its error bound.
    fn percentile(&self, k: usize, row: &[u64], layout: &Layout, q: f64, f: f64, p: f64) -> Percentile {
        let m = &self.accs[k];
        let (lo, w) = (layout.slots[k].lo, layout.slots[k].width);
        let hi = lo + w * BINS as f64;
        let target = q * m.n as f64;
        let (below, counts, above) = (row[0], &row[1..=BINS], row[BINS + 1]);
        let (value, error) = if target <= below as f64 && below > 0 {
            let gap = (lo - m.min).max(0.0);
            (m.min + gap * target / below as f64, gap)
        } else {
            let mut cum = below as f64;
            let mut found = None;
            for (b, &c) in counts.iter().enumerate() {
                let c = c as f64;
                if c > 0.0 && cum + c >= target {
                    let x = lo + w * (b as f64 + ((target - cum) / c).clamp(0.0, 1.0));
                    found = Some((x, w));
                    break;
                }
                cum += c;
            }
            found.unwrap_or_else(|| {
                let gap = (m.max - hi).max(0.0);
                let into = if above > 0 {
                    ((target - cum) / above as f64).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                (hi + gap * into, gap.max(w))
            })
        };
        Percentile {
            p,
            value: value.clamp(m.min, m.max) / f,
            error: error / f,
        }
    }
}

/// A histogram count: 64 bits in [`Stats::hist`], 16 in [`Stats::recent`].
trait Count: Copy + std::ops::AddAssign {
    const ONE: Self;
}

impl Count for u64 {
    const ONE: u64 = 1;
}

impl Count for u16 {
    const ONE: u16 = 1;
}

/// Add one present value to an output's moments and histogram (a value
/// that is NaN or infinite counts as non-finite).
#[inline]
fn add_one<C: Count>(a: &mut Acc, slot: &Slot, row: &mut [C], x: f64) {
    if !x.is_finite() {
        a.non_finite += 1;
        return;
    }
    let d = x - slot.shift;
    a.n += 1;
    a.sum += d;
    a.sum2 += d * d;
    if x < a.min {
        a.min = x;
    }
    if x > a.max {
        a.max = x;
    }
    row[bin(slot, x)] += C::ONE;
}

/// Add the values of `N` outputs of a group (lanes `first`..`first + N`
/// of `values`), every one present, to their moments and histograms
/// (`rows`: from the first one's row, their `N` [`ROW`]s of counts one
/// after the other and what a masked slot may index past them):
/// [`add_one`]'s arithmetic in each lane of `V`, in sample order, with the
/// accumulators in registers across the block. Where the build has AVX,
/// all four of a group in one `f64x4` (one register a value); elsewhere
/// two at a time in `f64x2`, each pair through the whole block, so that
/// its accumulators and constants fit the 16 SSE registers.
///
/// A value that is NaN or ±∞ makes its lane's d = x − s, and so its sum,
/// NaN or ±∞, and a sum once not finite stays so; finite sums at the end
/// therefore mean that every value was finite, and the block is kept,
/// without a pass of its own over the values to check them first. Else
/// (or if a sum overflowed) the block's counts are taken back, by the
/// same slots, and the outputs go through [`add_one`], one by one.
#[inline]
fn add_lanes<V: BinLanes<N>, const N: usize>(
    accs: &mut [Acc; N],
    slots: &[Slot; N],
    rows: &mut [u16],
    values: &[Lanes],
    first: usize,
) {
    let rows = &mut rows[..span(N)];
    let lanes = |f: fn(&Slot) -> f64| V::from_array(slots.each_ref().map(f));
    let (shift, lo, inv_width) = (lanes(|s| s.shift), lanes(|s| s.lo), lanes(|s| s.inv_width));
    let mut sum = V::from_array(accs.each_ref().map(|a| a.sum));
    let mut sum2 = V::from_array(accs.each_ref().map(|a| a.sum2));
    let mut min = V::from_array(accs.each_ref().map(|a| a.min));
    let mut max = V::from_array(accs.each_ref().map(|a| a.max));
    let (zero, one, top) = (V::splat(0.0), V::splat(1.0), V::splat((BINS + 1) as f64));
    // bin(): t clamped to [0, BINS + 1] (a NaN to 0), then truncated; the
    // count of lane l's slot k at l · ROW + k.
    let counts = |x: V| {
        let t = (x - lo) * inv_width + one;
        let k = lt_select(gt_select(t, zero), top).truncated();
        std::array::from_fn::<usize, N, _>(|l| l * ROW + (k[l] & SLOT_MASK))
    };
    let pick = |x: &Lanes| V::from_array(std::array::from_fn(|l| x[first + l]));
    // Each lane's operations are add_one's in the same order (IEEE
    // arithmetic rounds the same in a lane as in a scalar).
    for x in values {
        let x = pick(x);
        let d = x - shift;
        sum = sum + d;
        sum2 = sum2 + d * d;
        // The same comparisons as add_one's, so the same extremes (x is finite).
        min = lt_select(x, min);
        max = gt_select(x, max);
        for c in counts(x) {
            rows[c] += 1;
        }
    }
    let (sum, sum2, min, max) = (sum.to_array(), sum2.to_array(), min.to_array(), max.to_array());
    if sum.iter().all(|s| s.is_finite()) {
        for (l, a) in accs.iter_mut().enumerate() {
            a.n += values.len() as u64;
            (a.sum, a.sum2, a.min, a.max) = (sum[l], sum2[l], min[l], max[l]);
        }
        return;
    }
    for x in values {
        for c in counts(pick(x)) {
            rows[c] -= 1;
        }
    }
    for (l, (a, slot)) in accs.iter_mut().zip(slots).enumerate() {
        let row = &mut rows[l * ROW..(l + 1) * ROW];
        for x in values {
            add_one(a, slot, row, x[first + l]);
        }
    }
}

/// What [`add_lanes`] needs of a SIMD type of `N` lanes: the arithmetic,
/// the extremes' selects, to and from arrays, and the bins' truncation.
trait BinLanes<const N: usize>:
    Extremes + std::ops::Add<Output = Self> + std::ops::Sub<Output = Self> + std::ops::Mul<Output = Self>
{
    fn from_array(a: [f64; N]) -> Self;
    fn to_array(self) -> [f64; N];
    fn splat(x: f64) -> Self;
    /// t truncated in each lane, for t in [0, BINS + 1], in its low 16 bits.
    fn truncated(self) -> [usize; N];
}

impl BinLanes<2> for f64x2 {
    #[inline(always)]
    fn from_array(a: [f64; 2]) -> Self {
        f64x2::from(a)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 2] {
        f64x2::to_array(self)
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        f64x2::splat(x)
    }
    #[inline(always)]
    fn truncated(self) -> [usize; 2] {
        truncated(self).map(|k| k as usize)
    }
}

impl BinLanes<4> for wide::f64x4 {
    #[inline(always)]
    fn from_array(a: [f64; 4]) -> Self {
        wide::f64x4::from(a)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        wide::f64x4::to_array(self)
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        wide::f64x4::splat(x)
    }
    #[inline(always)]
    fn truncated(self) -> [usize; 4] {
        truncated_x4(self).map(|k| k as usize)
    }
}

/// Add one output's values of a block (lane `l` of a group's `values`),
/// every one present, to its moments and histogram (`counts`: its row and
/// what follows, which a masked slot may index): [`add_one`]'s arithmetic
/// in sample order with the accumulators in registers, and, as in
/// [`add_lanes`], no test a value for being finite: a finite sum at the end
/// proves them all finite; else the counts are taken back and the values
/// go through [`add_one`].
#[inline]
fn add_column(a: &mut Acc, slot: &Slot, counts: &mut [u16; SLOT_MASK + 1], values: &[Lanes], l: usize) {
    let (mut sum, mut sum2, mut min, mut max) = (a.sum, a.sum2, a.min, a.max);
    for x in values.iter().map(|v| v[l]) {
        let d = x - slot.shift;
        sum += d;
        sum2 += d * d;
        if x < min {
            min = x;
        }
        if x > max {
            max = x;
        }
        counts[bin(slot, x) & SLOT_MASK] += 1;
    }
    if sum.is_finite() {
        a.n += values.len() as u64;
        (a.sum, a.sum2, a.min, a.max) = (sum, sum2, min, max);
        return;
    }
    for x in values.iter().map(|v| v[l]) {
        counts[bin(slot, x) & SLOT_MASK] -= 1;
    }
    let row = &mut counts[..ROW];
    for x in values.iter().map(|v| v[l]) {
        add_one(a, slot, row, x);
    }
}

/// The two selects of the extremes, in lanes of `f64x2` (the statistics,
/// the model error's σ): [`lt_select`], [`gt_select`].
pub(crate) trait Extremes: Copy {
    /// `if a < b { a } else { b }` in each lane.
    fn lt(a: Self, b: Self) -> Self;
    /// `if a > b { a } else { b }` in each lane.
    fn gt(a: Self, b: Self) -> Self;
}

/// SSE2's `minpd` and `maxpd` are exactly the selects (the second operand
/// when they are equal, ±0 included, or one is NaN), so on x86-64 one
/// instruction each; elsewhere the comparison and select.
macro_rules! extremes {
    ($($t:ty),*) => {$(
        impl Extremes for $t {
            #[inline(always)]
            fn lt(a: Self, b: Self) -> Self {
                #[cfg(target_feature = "sse2")]
                {
                    a.fast_min(b)
                }
                #[cfg(not(target_feature = "sse2"))]
                {
                    a.simd_lt(b).select(a, b)
                }
            }
            #[inline(always)]
            fn gt(a: Self, b: Self) -> Self {
                #[cfg(target_feature = "sse2")]
                {
                    a.fast_max(b)
                }
                #[cfg(not(target_feature = "sse2"))]
                {
                    a.simd_gt(b).select(a, b)
                }
            }
        }
    )*};
}
extremes!(f64x2, wide::f64x4);

/// `if a < b { a } else { b }` in each lane ([`Extremes`]).
#[inline(always)]
pub(crate) fn lt_select<T: Extremes>(a: T, b: T) -> T {
    T::lt(a, b)
}

/// `if a > b { a } else { b }` in each lane ([`Extremes`]).
#[inline(always)]
pub(crate) fn gt_select<T: Extremes>(a: T, b: T) -> T {
    T::gt(a, b)
}

/// 2^52: t + 2^52, for 0 ≤ t < 2^51, is t rounded to the nearest integer
/// (ties to even) in the low bits of its mantissa.
const TWO_52: f64 = 4_503_599_627_370_496.0;

/// `t as i32` in each lane, for t in [0, BINS + 1] (never NaN: the clamp
/// before gives 0 for NaN), by exact lane arithmetic instead of two
/// saturating scalar conversions: s = t + 2^52 holds round(t) in its low
/// bits, one too many where it rounded up (s − 2^52 > t: both sides
/// exact), and round(t) − [rounded up] = ⌊t⌋ = t truncated (t ≥ 0).
#[inline(always)]
fn truncated(t: f64x2) -> [i64; 2] {
    let magic = f64x2::splat(TWO_52);
    let s = t + magic;
    // The comparison's all-ones lanes are −1 as integers.
    let up: i64x2 = cast((s - magic).simd_gt(t));
    let rounded: i64x2 = cast(s);
    ((rounded + up) & i64x2::splat(0xffff)).to_array()
}

/// The histogram slot of a finite `x`: 0 below the range, 1..=BINS the
/// bins, BINS + 1 at or above it. Branch-free selects; through i32, since
/// f64 → i32 is one conversion and f64 → usize several.
#[inline(always)]
fn bin(slot: &Slot, x: f64) -> usize {
    slot_of((x - slot.lo) * slot.inv_width + 1.0)
}

/// The slot of t = (x − lo)/width + 1, clamped in integers: t ≤ −1
/// truncates below 0, t in (−1, 0) to 0, NaN to 0: the same slots as
/// clamping t to [0, BINS + 1] first.
#[inline(always)]
fn slot_of(t: f64) -> usize {
    (t as i32).clamp(0, BINS as i32 + 1) as usize
}

/// [`truncated`] in the lanes of an `f64x4`, for t in [0, BINS + 1]: t
/// truncated (one exact rounding instruction with AVX) plus 2^52 holds it
/// in its low bits.
#[inline(always)]
fn truncated_x4(t: wide::f64x4) -> [u64; 4] {
    let s: [u64; 4] = cast(t.trunc() + wide::f64x4::splat(TWO_52));
    s.map(|s| s & 0xffff)
}

fn code_bit(codes: &mut Vec<&'static str>, code: &'static str) -> u64 {
    // Codes are &'static str: the same literal is almost always the same
    // pointer, so compare that first.
    if let Some(j) = codes
        .iter()
        .position(|c| (std::ptr::eq(c.as_ptr(), code.as_ptr()) && c.len() == code.len()) || *c == code)
    {
        return 1 << j;
    }
    if codes.len() < MAX_CODES {
        codes.push(code);
        1 << (codes.len() - 1)
    } else {
        OTHER_BIT
    }
}

fn mask_of(codes: &mut Vec<&'static str>, warnings: &[Warning]) -> u64 {
    warnings.iter().fold(0, |m, w| m | code_bit(codes, w.code.as_str()))
}

fn add_count(list: &mut Vec<(u64, u64)>, bits: u64, count: u64) {
    match list.iter_mut().find(|(b, _)| *b == bits) {
        Some((_, c)) => *c += count,
        None => list.push((bits, count)),
    }
}

/// The statistics of one output in case units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputSummary {
    /// `vehicle[1].impact_speed`, `restitution.site`, …
    pub name: String,
    /// 1 or 2 for a vehicle's quantity.
    pub vehicle: Option<usize>,
    /// The key and its object in `crash run --json`.
    pub key: &'static str,
    pub group: Option<&'static str>,
    pub label: &'static str,
    pub equation: &'static str,
    pub unit: &'static str,
    /// Samples with a value.
    pub count: u64,
    /// Samples with no value.
    pub missing: u64,
    pub missing_share: f64,
    /// Why: the samples with no value grouped by the set of warning codes
    /// present in them (an empty set: no warning), most frequent first.
    pub missing_reasons: Vec<MissingReason>,
    pub mean: Option<f64>,
    pub sd: Option<f64>,
    /// sd/√count, the sampling error of the mean.
    pub standard_error: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub percentiles: Vec<Percentile>,
    pub histogram: Option<Histogram>,
}

impl OutputSummary {
    /// The percentile p (in per cent) if reported.
    pub fn percentile(&self, p: f64) -> Option<&Percentile> {
        self.percentiles.iter().find(|x| (x.p - p).abs() < 1e-9)
    }
}

/// Samples with no value that had this set of warning codes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MissingReason {
    pub codes: Vec<&'static str>,
    pub count: u64,
    /// Share of all samples.
    pub share: f64,
}

/// One percentile, in case units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Percentile {
    /// In per cent (2.5, 5, 50, 95, 97.5).
    pub p: f64,
    pub value: f64,
    /// The value is within this of the sample percentile (one bin width
    /// inside the histogram's range; the gap to the extreme beyond it).
    pub error: f64,
}

/// An output's histogram in case units: bin j is [lo + j·width, lo + (j+1)·width).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Histogram {
    pub lo: f64,
    pub width: f64,
    pub counts: Vec<u64>,
    /// Samples below lo and at or above lo + BINS·width.
    pub below: u64,
    pub above: u64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_core::{Rng, SeedableRng};

    /// A block of `n` samples of `k` outputs: values around 0 with a few
    /// outside the histogram, NaN, ±∞ and −0 sprinkled in (one output in
    /// `special` of them), and some outputs missing in some samples.
    fn block(rng: &mut rand_xoshiro::Xoshiro256PlusPlus, k: usize, n: usize, special: u64) -> (Block, Vec<Vec<f64>>) {
        let mut b = Block::new(k);
        let mut columns = vec![Vec::new(); k];
        for j in 0..n {
            for (o, column) in columns.iter_mut().enumerate() {
                let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
                let x = match rng.next_u64() % special {
                    0 => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 1e300][j % 5],
                    _ => (u - 0.5) * 3.0 + o as f64,
                };
                b.values[(o / LANES) * BLOCK + j][o % LANES] = x;
                if rng.next_u64().is_multiple_of(special * 4) {
                    b.missing[o] |= 1 << j;
                    b.masks[j] = 1 << (o % 3);
                }
                column.push(x);
            }
            b.len += 1;
        }
        (b, columns)
    }

    #[test]
    fn lanes_truncate_as_the_scalar_conversion() {
        // Every clamped t: integers, their neighbours by an ulp, halves
        // (the ties of the rounding), and random values, in [0, BINS + 1].
        let mut ts = vec![0.0, -0.0, (BINS + 1) as f64, f64::MIN_POSITIVE, 0.5, 1.5, 2.5];
        for k in 0..=BINS + 1 {
            let x = k as f64;
            ts.extend([x, x + 0.5, x - 0.5, x.next_up(), x.next_down(), x + 0.25, x + 0.75]);
        }
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(9);
        for _ in 0..100_000 {
            ts.push((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * (BINS + 1) as f64);
        }
        let clamp = |t: f64x2| lt_select(gt_select(t, f64x2::splat(0.0)), f64x2::splat((BINS + 1) as f64));
        for w in ts.chunks_exact(2) {
            let t = clamp(f64x2::from([w[0], w[1]]));
            let scalar = t.to_array().map(|t| t as i32 as i64);
            assert_eq!(truncated(t), scalar, "{w:?}");
        }
        let clamp4 = |t: wide::f64x4| {
            let (zero, top) = (wide::f64x4::splat(0.0), wide::f64x4::splat((BINS + 1) as f64));
            lt_select(gt_select(t, zero), top)
        };
        for w in ts.chunks_exact(4) {
            let t = clamp4(wide::f64x4::from([w[0], w[1], w[2], w[3]]));
            let scalar = t.to_array().map(|t| t as i32 as u64);
            assert_eq!(truncated_x4(t), scalar, "{w:?}");
        }
        // Outside the range and NaN: clamped first, as add_lanes does
        // in both widths.
        for w in [[-3.7, f64::NAN], [1e300, -0.2]] {
            let t = clamp(f64x2::from(w));
            let want = w.map(|x| if x > 1.0 { (BINS + 1) as i64 } else { 0 });
            assert_eq!(truncated(t), want);
        }
        let w = [-3.7, f64::NAN, 1e300, -0.2];
        let want = w.map(|x| if x > 1.0 { (BINS + 1) as u64 } else { 0 });
        assert_eq!(truncated_x4(clamp4(wide::f64x4::from(w))), want);
    }

    /// One group of [`LANES`] outputs (each with the pilot's range [−1, 1]
    /// and shift 0) holding `samples` (sample j's values at `samples[j]`):
    /// the layout, the block, and the statistics of the same values added
    /// one at a time by `add_one`.
    fn one_group(samples: &[Lanes]) -> (Layout, Block, Stats) {
        let mut pilot = Pilot::new(LANES);
        for o in 0..LANES {
            (pilot.n[o], pilot.sum[o], pilot.min[o], pilot.max[o]) = (1, 0.0, -1.0, 1.0);
        }
        let layout = pilot.layout();
        let mut b = Block::new(LANES);
        let mut plain = Stats::new(LANES);
        for (j, x) in samples.iter().enumerate() {
            b.values[j] = *x;
            for (o, &v) in x.iter().enumerate() {
                let row = &mut plain.hist[o * ROW..(o + 1) * ROW];
                add_one(&mut plain.accs[o], &layout.slots[o], row, v);
            }
        }
        b.len = samples.len();
        plain.samples = samples.len() as u64;
        (layout, b, plain)
    }

    #[test]
    fn lane_extremes_are_the_plain_selects_on_every_pair_of_specials() {
        // `Extremes` must be `if a < b { a } else { b }` (and `>`) bit for
        // bit, NaN and ±0 included: the plain select written here, against
        // every pair of these values, in both lanes.
        let values = [
            f64::NAN,
            -f64::NAN,
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1.5,
            -1.5,
            f64::MIN_POSITIVE,
            f64::MAX,
        ];
        let plain_lt: fn(f64, f64) -> f64 = |a, b| if a < b { a } else { b };
        let plain_gt: fn(f64, f64) -> f64 = |a, b| if a > b { a } else { b };
        for &a in &values {
            for &b in &values {
                let (x2, y2) = (wide::f64x2::from([a, -b]), wide::f64x2::from([b, a]));
                let (x4, y4) = (wide::f64x4::from([-a, 1.5, a, -b]), wide::f64x4::from([b, -b, -a, a]));
                let xs = [&x2.to_array()[..], &x4.to_array()[..]].concat();
                let ys = [&y2.to_array()[..], &y4.to_array()[..]].concat();
                let mins = [&lt_select(x2, y2).to_array()[..], &lt_select(x4, y4).to_array()[..]].concat();
                let maxs = [&gt_select(x2, y2).to_array()[..], &gt_select(x4, y4).to_array()[..]].concat();
                for (what, plain, got) in [("min", plain_lt, mins), ("max", plain_gt, maxs)] {
                    for k in 0..xs.len() {
                        let want = plain(xs[k], ys[k]);
                        assert_eq!(got[k].to_bits(), want.to_bits(), "{what} of {} and {}", xs[k], ys[k]);
                    }
                }
            }
        }
    }

    #[test]
    fn signed_zeros_keep_the_extremes_of_one_value_at_a_time() {
        // min and max of +0 and −0 in either order: the first seen stays
        // (x < min and x > max are false between them), as in add_one.
        // Output 0 sees 0, −0, 0; output 1 −0, 0, −0; 2: 0, 0, −0; 3: −0, −0, 0.
        let samples = [[0.0, -0.0, 0.0, -0.0], [-0.0, 0.0, 0.0, -0.0], [0.0, -0.0, -0.0, 0.0]];
        let (layout, mut b, plain) = one_group(&samples);
        let mut lanes = Stats::new(LANES);
        lanes.push_block(&layout, &mut b);
        for (a, p) in lanes.accs.iter().zip(&plain.accs) {
            assert_eq!((a.min.to_bits(), a.max.to_bits()), (p.min.to_bits(), p.max.to_bits()));
        }
        assert_eq!(lanes, plain);
    }

    #[test]
    fn a_sum_that_overflows_takes_the_block_back() {
        // Every value finite, but lane 0's sum overflows to +∞ (and lane
        // 1's sum of squares): the block goes value by value, its lane
        // counts taken back, and ends as add_one's, bit for bit.
        let samples: Vec<Lanes> = (0..BLOCK)
            .map(|j| [1.5e308, 1e200 * (j as f64 - 30.0), 0.01 * j as f64, -0.5])
            .collect();
        let (layout, mut b, plain) = one_group(&samples);
        let mut lanes = Stats::new(LANES);
        lanes.push_block(&layout, &mut b);
        assert_eq!(plain.accs[0].sum.to_bits(), f64::INFINITY.to_bits());
        assert_eq!(plain.accs[1].sum2.to_bits(), f64::INFINITY.to_bits());
        for (a, p) in lanes.accs.iter().zip(&plain.accs) {
            assert_eq!(format!("{a:?}"), format!("{p:?}"));
        }
        assert_eq!(lanes, plain);
        // The padding past the last row is never counted in.
        assert!(lanes.counts().skip(LANES * ROW).all(|c| c == 0));
    }

    #[test]
    fn an_output_outside_the_groups_gives_the_bits_of_one_value_at_a_time() {
        // The 5th output of 5 (a group of one) with no sample missing:
        // its column in registers, and, with a NaN, an ∞ or a sum that
        // overflows among the values, the counts taken back and add_one's.
        let k = LANES + 1;
        let mut pilot = Pilot::new(k);
        for o in 0..k {
            (pilot.n[o], pilot.sum[o], pilot.min[o], pilot.max[o]) = (1, 0.0, -1.0, 1.0);
        }
        let layout = pilot.layout();
        for special in [None, Some(f64::NAN), Some(f64::INFINITY), Some(1.5e308)] {
            let (mut lanes, mut plain) = (Stats::new(k), Stats::new(k));
            let mut b = Block::new(k);
            for j in 0..BLOCK {
                let x = match special {
                    Some(v) if j % 9 == 4 => v,
                    _ => 0.37 * j as f64 - 11.0 + [0.0, -0.0][j % 2],
                };
                b.values[BLOCK + j][0] = x;
                let row = &mut plain.hist[LANES * ROW..(LANES + 1) * ROW];
                add_one(&mut plain.accs[LANES], &layout.slots[LANES], row, x);
                // The first group: all zeros, as the block holds them.
                for o in 0..LANES {
                    let row = &mut plain.hist[o * ROW..(o + 1) * ROW];
                    add_one(&mut plain.accs[o], &layout.slots[o], row, 0.0);
                }
            }
            b.len = BLOCK;
            plain.samples = BLOCK as u64;
            lanes.push_block(&layout, &mut b);
            assert_eq!(format!("{:?}", lanes.accs[LANES]), format!("{:?}", plain.accs[LANES]));
            assert_eq!(lanes, plain, "{special:?}");
        }
    }

    #[test]
    fn a_block_in_lanes_gives_the_bits_of_one_value_at_a_time() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(3);
        for (k, special) in [(37, 1000), (8, 40), (4, 1_000_000), (9, 7), (1, 5)] {
            let mut pilot = Pilot::new(k);
            for o in 0..k {
                (pilot.n[o], pilot.sum[o], pilot.min[o], pilot.max[o]) =
                    (10, 10.0 * o as f64, o as f64 - 1.0, o as f64 + 1.0);
            }
            let layout = pilot.layout();
            let (mut lanes, mut plain) = (Stats::new(k), Stats::new(k));
            lanes.codes = vec!["a", "b", "c"];
            plain.codes = lanes.codes.clone();
            for n in [64, 64, 17, 64] {
                let (mut b, columns) = block(&mut rng, k, n, special);
                // One value at a time: add_one, or the missing count.
                plain.samples += n as u64;
                for (o, column) in columns.iter().enumerate() {
                    let (slot, row) = (&layout.slots[o], &mut plain.hist[o * ROW..(o + 1) * ROW]);
                    for (j, &x) in column.iter().enumerate() {
                        if b.missing[o] & (1 << j) != 0 {
                            add_count(&mut plain.accs[o].missing, b.masks[j], 1);
                        } else {
                            add_one(&mut plain.accs[o], slot, row, x);
                        }
                    }
                }
                lanes.push_block(&layout, &mut b);
                assert!(b.is_empty() && b.missing.iter().all(|&m| m == 0));
            }
            for (a, b) in lanes.accs.iter().zip(&plain.accs) {
                assert_eq!(format!("{a:?}"), format!("{b:?}"));
                assert_eq!((a.sum.to_bits(), a.sum2.to_bits()), (b.sum.to_bits(), b.sum2.to_bits()));
            }
            assert_eq!(lanes, plain);
        }
    }
}
