//! Fuzzy operators: T-norms (AND, implication), S-norms (OR, aggregation) and hedges, with
//! fuzzylite's names and formulas.

macro_rules! named_enum {
    ($(#[$m:meta])* $name:ident { $($(#[$vm:meta])* $v:ident = $s:literal),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name { $($(#[$vm])* $v),* }
        impl $name {
            /// The FLL class name.
            pub fn fll_name(self) -> &'static str { match self { $($name::$v => $s),* } }
            /// Parse an FLL class name.
            pub fn from_fll(s: &str) -> Option<Self> { match s { $($s => Some($name::$v),)* _ => None } }
            /// All FLL names, for error messages.
            pub fn all_names() -> &'static [&'static str] { &[$($s),*] }
        }
    };
}

named_enum!(
    /// T-norms: conjunction and implication.
    TNorm {
        /// min(a, b) — the dissertation's AND (§3.10, appendix C.11).
        Minimum = "Minimum",
        /// a·b.
        AlgebraicProduct = "AlgebraicProduct",
        /// max(0, a + b − 1).
        BoundedDifference = "BoundedDifference",
        /// min(a, b) if max(a, b) = 1, else 0.
        DrasticProduct = "DrasticProduct",
        /// ab / (2 − (a + b − ab)).
        EinsteinProduct = "EinsteinProduct",
        /// ab / (a + b − ab).
        HamacherProduct = "HamacherProduct",
        /// min(a, b) if a + b > 1, else 0.
        NilpotentMinimum = "NilpotentMinimum",
    }
);

named_enum!(
    /// S-norms: disjunction and aggregation.
    SNorm {
        /// max(a, b).
        Maximum = "Maximum",
        /// a + b − ab (probabilistic sum).
        AlgebraicSum = "AlgebraicSum",
        /// min(1, a + b).
        BoundedSum = "BoundedSum",
        /// max(a, b) if min(a, b) = 0, else 1.
        DrasticSum = "DrasticSum",
        /// (a + b) / (1 + ab).
        EinsteinSum = "EinsteinSum",
        /// (a + b − 2ab) / (1 − ab).
        HamacherSum = "HamacherSum",
        /// max(a, b) if a + b < 1, else 1.
        NilpotentMaximum = "NilpotentMaximum",
        /// (a + b) / max(1, max(a, b)).
        NormalizedSum = "NormalizedSum",
        /// a + b.
        UnboundedSum = "UnboundedSum",
    }
);

named_enum!(
    /// Hedges on a proposition (`x is very LN`); applied right to left as in fuzzylite.
    Hedge {
        /// Always 1 (`x is any`).
        Any = "any",
        /// Intensification: 2μ² for μ ≤ ½, else 1 − 2(1 − μ)².
        Extremely = "extremely",
        /// 1 − μ.
        Not = "not",
        /// √(μ/2) for μ ≤ ½, else 1 − √((1 − μ)/2).
        Seldom = "seldom",
        /// √μ.
        Somewhat = "somewhat",
        /// μ².
        Very = "very",
    }
);

impl TNorm {
    /// Apply the norm.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => (a + b - 1.0).max(0.0),
            TNorm::DrasticProduct => {
                if a.max(b) == 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
            TNorm::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if a + b != 0.0 {
                    (a * b) / (a + b - a * b)
                } else {
                    0.0
                }
            }
            TNorm::NilpotentMinimum => {
                if a + b > 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
        }
    }
}

impl SNorm {
    /// Apply the norm.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => (a + b).min(1.0),
            SNorm::DrasticSum => {
                if a.min(b) == 0.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if a * b != 1.0 {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                } else {
                    1.0
                }
            }
            SNorm::NilpotentMaximum => {
                if a + b < 1.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::NormalizedSum => (a + b) / 1.0f64.max(a.max(b)),
            SNorm::UnboundedSum => a + b,
        }
    }

    /// True when folding piecewise-linear sets with this norm keeps them piecewise linear with
    /// kinks only where two operands cross (or their sum crosses 1), so integration is exact.
    pub fn preserves_linearity(self) -> bool {
        matches!(
            self,
            SNorm::Maximum | SNorm::BoundedSum | SNorm::UnboundedSum
        )
    }
}

impl Hedge {
    /// Apply the hedge to a membership degree.
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Hedge::Any => 1.0,
            Hedge::Extremely => {
                if x <= 0.5 {
                    2.0 * x * x
                } else {
                    1.0 - 2.0 * (1.0 - x) * (1.0 - x)
                }
            }
            Hedge::Not => 1.0 - x,
            Hedge::Seldom => {
                if x <= 0.5 {
                    (0.5 * x).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - x)).sqrt()
                }
            }
            Hedge::Somewhat => x.sqrt(),
            Hedge::Very => x * x,
        }
    }
}
