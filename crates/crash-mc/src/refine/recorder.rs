//! The event data recorders as evidence of the refinement (issue 12): each
//! recorded value that a branch also gives (impact speed, longitudinal and
//! lateral delta-V; `crash_core::edr::checks`) adds the residual
//!
//! r = (branch(x) − recorder(x)) / σ_branch,
//!
//! σ_branch the branch's model error of the impact-speed or delta-V pair at
//! the nominal inputs. The recorded value is itself an uncertain input of
//! the case (its Part 563 σ, or the case's), so its uncertainty enters as
//! that input's penalty z; the rows beside the pairs' reconcile the
//! recorder with the branches within both.

use super::{central_slopes, Linearised, Problem};
use crash_core::agreement::PairKind;
use crash_core::case::Case;
use crash_core::edr::{checks, RecorderQuantity};
use crash_core::reconstruct::Reconstruction;

/// Which branch a row compares with the recorder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Branch {
    Site,
    Damage,
}

/// The recorder rows of a refinement and their σ (SI).
#[derive(Clone, Debug, Default)]
pub(super) struct Evidence {
    rows: Vec<(usize, RecorderQuantity, Branch)>,
    sigma: Vec<f64>,
}

impl Evidence {
    /// The rows with both values at the nominal inputs (a site value that
    /// is the recorder's own, a missing run-out's, is no evidence).
    pub(super) fn new(case: &Case, nominal: &Reconstruction) -> Evidence {
        let mut out = Evidence::default();
        let priors = crash_core::agreement::priors_with_stated(case);
        for row in checks(case, nominal).rows {
            let kind = match row.quantity {
                RecorderQuantity::ImpactSpeed => PairKind::ImpactSpeed,
                _ => PairKind::DeltaV,
            };
            let tolerance = priors.tolerance(kind);
            let scale = |value: f64, branch: Branch| match row.quantity {
                RecorderQuantity::ImpactSpeed => value,
                _ => {
                    let v = &nominal;
                    match branch {
                        Branch::Site => v.site.vehicles[row.vehicle].delta_v,
                        Branch::Damage => v.damage.vehicles[row.vehicle].delta_v,
                    }
                    .unwrap_or(value)
                }
            };
            if let Some(x) = row.site.filter(|_| !row.site_from_recorder) {
                out.rows.push((row.vehicle, row.quantity, Branch::Site));
                out.sigma.push(tolerance.site.sigma(scale(x, Branch::Site)));
            }
            if let Some(x) = row.damage {
                out.rows.push((row.vehicle, row.quantity, Branch::Damage));
                out.sigma.push(tolerance.damage.sigma(scale(x, Branch::Damage)));
            }
        }
        out
    }

    /// How many rows.
    pub(super) fn len(&self) -> usize {
        self.rows.len()
    }

    /// branch − recorder of each row (SI) for the case as evaluated.
    fn differences(&self, case: &Case, rec: &Reconstruction) -> Vec<Option<f64>> {
        let all = checks(case, rec).rows;
        self.rows
            .iter()
            .map(|&(i, q, branch)| {
                let row = all.iter().find(|r| r.vehicle == i && r.quantity == q)?;
                let value = match branch {
                    Branch::Site => row.site,
                    Branch::Damage => row.damage,
                }?;
                Some(value - row.recorder)
            })
            .collect()
    }

    /// The scaled residuals r/σ; `None` where a row has no value.
    pub(super) fn residuals(&self, case: &Case, rec: &Reconstruction) -> Option<Vec<f64>> {
        self.differences(case, rec)
            .iter()
            .zip(&self.sigma)
            .map(|(d, s)| d.map(|d| d / s))
            .collect()
    }
}

/// ∂(scaled recorder residuals)/∂z_j, central where possible (one-sided at
/// a bound), as the pairs' rows.
pub(super) fn jacobian(pb: &mut Problem, z: &[f64]) -> Vec<Vec<f64>> {
    if pb.recorder.len() == 0 {
        return Vec::new();
    }
    let at = |pb: &mut Problem, zz: &[f64]| {
        let x = pb.x(zz);
        let rec = pb.ev.eval(&x);
        pb.recorder.differences(pb.ev.case(), &rec)
    };
    let d0 = at(pb, z);
    let mut jac = central_slopes(pb, z, &d0, at, |_, hi, lo| hi - lo);
    for (row, s) in jac.iter_mut().zip(&pb.recorder.sigma) {
        for v in row.iter_mut() {
            *v /= s;
        }
    }
    jac
}

/// Extend the verdict's linearised rows at z with the recorder's (after
/// the pairs' and the simulation pair's, as
/// [`super::simulation::extend_test`] does): their values branch − recorder
/// (SI), their response to the inputs per sd (`jac`; the recorded values
/// are uncertain inputs, so the recorder's own σ, Part 563's or the
/// case's, is in J J^T), and one model-error column a row, σ_branch at the
/// nominal inputs (the existing columns padded with zeros).
///
/// Each row's branch model error is its own column, independent of the
/// pairs' model errors of that branch and kind \[CHOICE\]: the recorder
/// is a third measurement, and a shared column would need the model-error
/// draws of `crate::model_error` replayed through the triples.
/// `None` when a row has no value at z. Nothing changes without rows, so a
/// case without a recorder gets the test it had.
pub(super) fn extend_test(pb: &mut Problem, z: &[f64], test: &mut Linearised) -> Option<()> {
    let q = pb.recorder.len();
    if q == 0 {
        return Some(());
    }
    let x = pb.x(z);
    let rec = pb.ev.eval(&x);
    let r0: Vec<f64> = pb
        .recorder
        .differences(pb.ev.case(), &rec)
        .into_iter()
        .map(|d| d.filter(|d| d.is_finite()))
        .collect::<Option<_>>()?;
    // `jacobian` gives the scaled rows (per σ_branch): back to SI per sd.
    let rows: Vec<Vec<f64>> = jacobian(pb, z)
        .into_iter()
        .zip(&pb.recorder.sigma)
        .map(|(row, s)| row.into_iter().map(|v| v * s).collect())
        .collect();
    let before = test.r.len();
    let own = pb.recorder.sigma.iter().enumerate().map(|(k, s)| {
        let mut col = vec![0.0; before + q];
        col[before + k] = *s;
        col
    });
    test.extend(r0, rows, own);
    Some(())
}
