//! The paper's published success rates (its Tables 1 and 2), for figures
//! that mark them beside ours. docs/protocol.md §4 lists the same numbers.

use silrrt_core::generate::{Env, SetKind};
use silrrt_learn::registry::{Combination, PlannerKind};

/// The paper's success rate (a fraction) of `planner` on `env`'s `set`,
/// where it published one: Table 1 for the test sets (SIL-RRT\* without and
/// with WSIL, RRT\*, MPNetNR; 2D, rigid, 3D) and Table 2 for the complex
/// ones (SIL-RRT\* without and with WSIL; all four robots).
pub fn success(env: Env, set: SetKind, planner: Combination) -> Option<f64> {
    use PlannerKind::{MpnetNr, RrtStar, SilRrtStarPaper, SilRrtStarWsil};
    let percent = match (set, env, planner.preset()?) {
        (SetKind::Test, Env::TwoD, SilRrtStarPaper) => 99.30,
        (SetKind::Test, Env::TwoD, SilRrtStarWsil) => 99.13,
        (SetKind::Test, Env::TwoD, RrtStar) => 71.60,
        (SetKind::Test, Env::TwoD, MpnetNr) => 44.93,
        (SetKind::Test, Env::Rigid, SilRrtStarPaper) => 98.23,
        (SetKind::Test, Env::Rigid, SilRrtStarWsil) => 98.06,
        (SetKind::Test, Env::Rigid, RrtStar) => 74.70,
        (SetKind::Test, Env::Rigid, MpnetNr) => 49.53,
        (SetKind::Test, Env::ThreeD, SilRrtStarPaper | SilRrtStarWsil) => 100.0,
        (SetKind::Test, Env::ThreeD, RrtStar) => 17.20,
        (SetKind::Test, Env::ThreeD, MpnetNr) => 82.47,
        (SetKind::TestComplex, Env::TwoD, SilRrtStarPaper) => 96.46,
        (SetKind::TestComplex, Env::TwoD, SilRrtStarWsil) => 96.13,
        (SetKind::TestComplex, Env::Rigid, SilRrtStarPaper) => 95.63,
        (SetKind::TestComplex, Env::Rigid, SilRrtStarWsil) => 95.12,
        (SetKind::TestComplex, Env::ThreeD, SilRrtStarPaper | SilRrtStarWsil) => 100.0,
        (SetKind::TestComplex, Env::Snake, SilRrtStarPaper) => 85.23,
        (SetKind::TestComplex, Env::Snake, SilRrtStarWsil) => 86.53,
        _ => return None,
    };
    Some(percent / 100.0)
}

/// Which table [`success`] takes a set's numbers from, for legends.
pub fn table(set: SetKind) -> Option<&'static str> {
    match set {
        SetKind::Test => Some("Table 1"),
        SetKind::TestComplex => Some("Table 2"),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_rates_only_where_the_paper_has_them() {
        assert_eq!(
            success(
                Env::TwoD,
                SetKind::Test,
                PlannerKind::SilRrtStarPaper.combination()
            ),
            Some(0.993)
        );
        assert_eq!(
            success(
                Env::Snake,
                SetKind::TestComplex,
                PlannerKind::SilRrtStarWsil.combination()
            ),
            Some(0.8653)
        );
        // No snake in Table 1, no uniform BiRRT* or shipped model anywhere.
        assert_eq!(
            success(
                Env::Snake,
                SetKind::Test,
                PlannerKind::RrtStar.combination()
            ),
            None
        );
        assert_eq!(
            success(
                Env::TwoD,
                SetKind::Test,
                PlannerKind::BirrtStar.combination()
            ),
            None
        );
        assert_eq!(
            success(
                Env::TwoD,
                SetKind::Test,
                PlannerKind::SilRrtStar.combination()
            ),
            None
        );
        assert_eq!(
            success(
                Env::TwoD,
                SetKind::TestHard,
                PlannerKind::RrtStar.combination()
            ),
            None
        );
        assert_eq!(table(SetKind::TestComplex), Some("Table 2"));
    }
}
