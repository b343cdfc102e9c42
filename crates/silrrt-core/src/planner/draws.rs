//! How a learned sampler draws around its network: the options, their
//! defaults, and the two named presets a user picks from (`--draws default`,
//! `--draws paper`), with one escape hatch (`--draw KEY=VALUE`) for
//! experiments.
//!
//! The options are plain numbers, so they live in the core beside the
//! planners: a plan request can name them without loading a network, and
//! the learned sampler (in `silrrt-learn`) reads them.

use crate::named::Named;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The default probability of a uniform draw instead of a learned one: a
/// tenth of the draws keep the search complete where the network points the
/// wrong way, and more would dilute the learned draws on the hard sets.
pub const DEFAULT_UNIFORM_MIX: f64 = 0.1;

/// The default [`DrawOptions::stall_growth`]: after `n` draws in a row that
/// added nothing to a tree, that tree's Gaussian is 1.2ⁿ times wider, up to
/// [`DEFAULT_MAX_WIDENING`]. A tree stalls when its end is in a pocket or
/// before a wall and the network keeps pointing at it; widening lets it find
/// the way out, and the cap keeps the draws near the tree.
pub const DEFAULT_STALL_GROWTH: f64 = 1.2;

/// The default [`DrawOptions::max_widening`]: a stalled tree's Gaussian
/// grows to at most 4 times the network's std.
pub const DEFAULT_MAX_WIDENING: f64 = 4.0;

/// The default [`DrawOptions::free_draw_tries`]: a learned draw samples its
/// mixture up to 10 times and keeps the first configuration that is free
/// and whose first step from the tree's node nearest to it is free too.
///
/// A learned draw lies within about a step of the tree, so one in collision
/// or behind an obstacle adds nothing; before a gap or in a pocket most of a
/// tree's mixture lies in the obstacles. The configurations and motions it
/// tests count among the plan's collision checks, and the draw is still one
/// sample (docs/protocol.md §3).
pub const DEFAULT_FREE_DRAW_TRIES: u32 = 10;

/// The default [`DrawOptions::mixture_draws`]: after a decoder call, a tree
/// takes up to 3 learned draws from that mixture, each around its newest
/// node at the time, while its branch goes on. The mixture is an offset from
/// the newest node, so it stays a prediction of the next step along the
/// branch, and a decoder call is the largest cost of a learned draw.
pub const DEFAULT_MIXTURE_DRAWS: u32 = 3;

/// What a learned sampler does around its network: how often it draws
/// uniformly, how it widens a stalled tree's mixture, how hard it looks for
/// a free draw and how often it calls the decoder.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DrawOptions {
    /// Probability of a uniform draw instead of a learned one.
    pub uniform_mix: f64,
    /// Factor by which a tree's std grows per consecutive draw that left
    /// its newest node unchanged (1 = off); see [`DEFAULT_STALL_GROWTH`].
    pub stall_growth: f64,
    /// The largest factor that widening reaches (infinity: no cap); see
    /// [`DEFAULT_MAX_WIDENING`].
    pub max_widening: f64,
    /// How many configurations a learned draw may sample from its mixture
    /// to find one that is free and reachable by a free first step (1: the
    /// paper's, a draw may collide); see [`DEFAULT_FREE_DRAW_TRIES`].
    pub free_draw_tries: u32,
    /// How many learned draws in a row a tree may take from one decoded
    /// mixture while its branch goes on (1: the decoder runs whenever its
    /// input changed); see [`DEFAULT_MIXTURE_DRAWS`].
    pub mixture_draws: u32,
}

impl Default for DrawOptions {
    fn default() -> Self {
        DrawPreset::Default.options()
    }
}

impl DrawOptions {
    /// The default options with another uniform mix.
    pub fn with_uniform_mix(uniform_mix: f64) -> Self {
        DrawOptions {
            uniform_mix,
            ..DrawOptions::default()
        }
    }

    /// The widening of a tree after `stalls` draws in a row that added
    /// nothing to it: `stall_growth^stalls`, at most `max_widening`.
    pub fn widening(&self, stalls: u32) -> f64 {
        self.stall_growth
            .powi(stalls.min(30) as i32)
            .min(self.max_widening)
    }

    /// The options checked: the uniform mix in [0, 1], a stall growth and a
    /// largest widening of at least 1, at least one try per draw and one
    /// draw per decoded mixture. The error names the key as `--draw`
    /// spells it.
    pub fn checked(self) -> Result<DrawOptions, DrawError> {
        let bad = |key: DrawKey, problem: String| Err(DrawError::Value { key, problem });
        if !(0.0..=1.0).contains(&self.uniform_mix) {
            return bad(
                DrawKey::UniformMix,
                format!("must be in [0, 1], got {}", self.uniform_mix),
            );
        }
        // Every other option is a factor or a count of at least one.
        for &key in DrawKey::ALL.iter().filter(|&&k| k != DrawKey::UniformMix) {
            let v = key.get(&self);
            if v.is_nan() || v < 1.0 {
                return bad(key, format!("must be at least 1, got {v}"));
            }
        }
        Ok(self)
    }
}

/// The named sets of draw options a user picks from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DrawPreset {
    /// silrrt's draws, chosen on the validation sets: free draws
    /// ([`DEFAULT_FREE_DRAW_TRIES`]) and up to [`DEFAULT_MIXTURE_DRAWS`]
    /// draws per decoder call.
    #[default]
    Default,
    /// The paper's draw: one configuration per draw (it may collide) and
    /// one decoder call per changed input. The uniform mix and the stall
    /// widening, which the paper does not give, are the defaults.
    Paper,
}

impl Named for DrawPreset {
    const ALL: &'static [DrawPreset] = &[DrawPreset::Default, DrawPreset::Paper];

    fn name(self) -> &'static str {
        match self {
            DrawPreset::Default => "default",
            DrawPreset::Paper => "paper",
        }
    }
}

impl DrawPreset {
    /// The preset's options.
    pub fn options(self) -> DrawOptions {
        let default = DrawOptions {
            uniform_mix: DEFAULT_UNIFORM_MIX,
            stall_growth: DEFAULT_STALL_GROWTH,
            max_widening: DEFAULT_MAX_WIDENING,
            free_draw_tries: DEFAULT_FREE_DRAW_TRIES,
            mixture_draws: DEFAULT_MIXTURE_DRAWS,
        };
        match self {
            DrawPreset::Default => default,
            DrawPreset::Paper => DrawOptions {
                free_draw_tries: 1,
                mixture_draws: 1,
                ..default
            },
        }
    }
}

/// One draw option, as `--draw KEY=VALUE` names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DrawKey {
    /// [`DrawOptions::uniform_mix`].
    UniformMix,
    /// [`DrawOptions::stall_growth`].
    StallGrowth,
    /// [`DrawOptions::max_widening`].
    MaxWidening,
    /// [`DrawOptions::free_draw_tries`].
    FreeDrawTries,
    /// [`DrawOptions::mixture_draws`].
    MixtureDraws,
}

impl Named for DrawKey {
    const ALL: &'static [DrawKey] = &[
        DrawKey::UniformMix,
        DrawKey::StallGrowth,
        DrawKey::MaxWidening,
        DrawKey::FreeDrawTries,
        DrawKey::MixtureDraws,
    ];

    fn name(self) -> &'static str {
        match self {
            DrawKey::UniformMix => "uniform-mix",
            DrawKey::StallGrowth => "stall-growth",
            DrawKey::MaxWidening => "max-widening",
            DrawKey::FreeDrawTries => "free-draw-tries",
            DrawKey::MixtureDraws => "mixture-draws",
        }
    }
}

impl DrawKey {
    /// The option's value in `o`.
    pub fn get(self, o: &DrawOptions) -> f64 {
        match self {
            DrawKey::UniformMix => o.uniform_mix,
            DrawKey::StallGrowth => o.stall_growth,
            DrawKey::MaxWidening => o.max_widening,
            DrawKey::FreeDrawTries => f64::from(o.free_draw_tries),
            DrawKey::MixtureDraws => f64::from(o.mixture_draws),
        }
    }

    /// Sets the option in `o` (a whole-number key takes `value`'s integer
    /// part; [`DrawOverride`]'s parser refuses fractions for them).
    pub fn set(self, o: &mut DrawOptions, value: f64) {
        match self {
            DrawKey::UniformMix => o.uniform_mix = value,
            DrawKey::StallGrowth => o.stall_growth = value,
            DrawKey::MaxWidening => o.max_widening = value,
            DrawKey::FreeDrawTries => o.free_draw_tries = value as u32,
            DrawKey::MixtureDraws => o.mixture_draws = value as u32,
        }
    }
}

/// Why draw options were refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DrawError {
    /// `--draw` was not `KEY=VALUE` with a known key.
    #[error("--draw {given}: expected KEY=VALUE with KEY one of {}", DrawKey::names().join(", "))]
    Syntax {
        /// What was given.
        given: String,
    },
    /// A value that does not parse, or is out of range.
    #[error("--draw {}: {problem}", key.name())]
    Value {
        /// The option.
        key: DrawKey,
        /// What is wrong with its value.
        problem: String,
    },
}

/// One change to a preset's options (`--draw uniform-mix=0.2`): the escape
/// hatch for experiments. Serialised as the command line spells it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct DrawOverride {
    /// The option.
    pub key: DrawKey,
    /// Its new value.
    pub value: f64,
}

impl FromStr for DrawOverride {
    type Err = DrawError;

    fn from_str(s: &str) -> Result<Self, DrawError> {
        let syntax = || DrawError::Syntax {
            given: s.to_string(),
        };
        let (key, value) = s.split_once('=').ok_or_else(syntax)?;
        let key = DrawKey::from_name(key.trim()).ok_or_else(syntax)?;
        let value: f64 = value.trim().parse().map_err(|_| DrawError::Value {
            key,
            problem: format!("`{}` is not a number", value.trim()),
        })?;
        let whole = matches!(key, DrawKey::FreeDrawTries | DrawKey::MixtureDraws);
        if whole && !(value.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&value)) {
            return Err(DrawError::Value {
                key,
                problem: format!("must be a whole number, got {value}"),
            });
        }
        Ok(DrawOverride { key, value })
    }
}

impl TryFrom<String> for DrawOverride {
    type Error = DrawError;

    fn try_from(s: String) -> Result<Self, DrawError> {
        s.parse()
    }
}

impl fmt::Display for DrawOverride {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.key.name(), self.value)
    }
}

impl From<DrawOverride> for String {
    fn from(o: DrawOverride) -> String {
        o.to_string()
    }
}

/// A preset and the changes made to it: what a plan request, or a
/// benchmark of several planners, says about the learned draws.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct DrawChoice {
    /// The learned draws: `default` (silrrt's) or `paper` (one try per
    /// draw, one decoder call per changed input).
    #[serde(rename = "draws")]
    #[cfg_attr(
        feature = "clap",
        arg(long = "draws", default_value = "default", value_parser = crate::named::parser::<DrawPreset>())
    )]
    pub preset: DrawPreset,
    /// Change one draw option of the preset, for experiments (repeatable):
    /// uniform-mix, stall-growth, max-widening, free-draw-tries or
    /// mixture-draws, e.g. `--draw uniform-mix=0.2`.
    #[serde(rename = "draw")]
    #[cfg_attr(feature = "clap", arg(long = "draw", value_name = "KEY=VALUE"))]
    pub overrides: Vec<DrawOverride>,
}

impl DrawChoice {
    /// A preset, unchanged.
    pub fn preset(preset: DrawPreset) -> DrawChoice {
        DrawChoice {
            preset,
            overrides: Vec::new(),
        }
    }

    /// The preset with the changes that make `options` (none for a value
    /// the preset already has), as a front end with its own sliders builds
    /// it.
    pub fn of_options(preset: DrawPreset, options: DrawOptions) -> DrawChoice {
        let base = preset.options();
        DrawChoice {
            preset,
            overrides: DrawKey::ALL
                .iter()
                .filter(|k| k.get(&base) != k.get(&options))
                .map(|&key| DrawOverride {
                    key,
                    value: key.get(&options),
                })
                .collect(),
        }
    }

    /// The options: the preset's, with the overrides applied, checked.
    pub fn options(&self) -> Result<DrawOptions, DrawError> {
        let mut o = self.preset.options();
        for change in &self.overrides {
            change.key.set(&mut o, change.value);
        }
        o.checked()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_presets_differ_in_tries_and_decoder_calls_alone() {
        let d = DrawPreset::Default.options();
        let p = DrawPreset::Paper.options();
        assert_eq!((d.free_draw_tries, d.mixture_draws), (10, 3));
        assert_eq!((p.free_draw_tries, p.mixture_draws), (1, 1));
        assert_eq!(
            DrawOptions {
                free_draw_tries: 10,
                mixture_draws: 3,
                ..p
            },
            d
        );
        assert_eq!(DrawOptions::default(), d);
    }

    #[test]
    fn overrides_parse_apply_in_order_and_round_trip() {
        let choice = DrawChoice {
            preset: DrawPreset::Paper,
            overrides: vec![
                "uniform-mix=0.2".parse().unwrap(),
                "free-draw-tries = 5".parse().unwrap(),
                "uniform-mix=0.3".parse().unwrap(),
            ],
        };
        let o = choice.options().unwrap();
        assert_eq!(
            (o.uniform_mix, o.free_draw_tries, o.mixture_draws),
            (0.3, 5, 1)
        );
        let json = serde_json::to_string(&choice).unwrap();
        assert!(
            json.contains("\"draws\":\"paper\",\"draw\":[\"uniform-mix=0.2\""),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<DrawChoice>(&json).unwrap(), choice);
        let inf: DrawOverride = "max-widening=inf".parse().unwrap();
        assert_eq!(inf.value, f64::INFINITY);
    }

    #[test]
    fn bad_overrides_name_the_key_and_the_problem() {
        let e = "uniform_mix=0.2".parse::<DrawOverride>().unwrap_err();
        assert!(e.to_string().contains("uniform-mix, stall-growth"), "{e}");
        let e = "free-draw-tries=2.5".parse::<DrawOverride>().unwrap_err();
        assert!(
            e.to_string()
                .starts_with("--draw free-draw-tries: must be a whole"),
            "{e}"
        );
        let e = "stall-growth=fast".parse::<DrawOverride>().unwrap_err();
        assert!(e.to_string().contains("`fast` is not a number"), "{e}");
        for (given, key) in [
            ("uniform-mix=1.5", "uniform-mix"),
            ("stall-growth=0.5", "stall-growth"),
            ("max-widening=nan", "max-widening"),
            ("free-draw-tries=0", "free-draw-tries"),
            ("mixture-draws=0", "mixture-draws"),
        ] {
            let choice = DrawChoice {
                preset: DrawPreset::Default,
                overrides: vec![given.parse().unwrap()],
            };
            let e = choice.options().unwrap_err().to_string();
            assert!(e.starts_with(&format!("--draw {key}:")), "{e}");
        }
    }

    #[test]
    fn options_become_the_fewest_changes_to_a_preset() {
        let mut o = DrawPreset::Paper.options();
        assert!(
            DrawChoice::of_options(DrawPreset::Paper, o)
                .overrides
                .is_empty()
        );
        o.uniform_mix = 0.25;
        o.mixture_draws = 4;
        let c = DrawChoice::of_options(DrawPreset::Paper, o);
        assert_eq!(c.overrides.len(), 2);
        assert_eq!(c.options().unwrap(), o);
    }

    #[test]
    fn widening_grows_to_its_cap() {
        let o = DrawOptions::default();
        assert_eq!(o.widening(0), 1.0);
        assert!((o.widening(2) - 1.44).abs() < 1e-12);
        assert_eq!(o.widening(100), DEFAULT_MAX_WIDENING);
    }
}
