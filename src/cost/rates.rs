//! The cost model's rates, read by name from the catalog's `[[rate]]`
//! entries (`src/catalog/data/rates.toml` holds the defaults and their
//! sources; a user's catalog file overrides any of them).

use super::CostError;
use crate::catalog::Catalog;
use serde::Serialize;
use std::collections::BTreeMap;

macro_rules! rates {
    ($( $(#[$doc:meta])* $name:ident ),* $(,)?) => {
        /// Every rate the cost model uses, in the unit its name carries.
        #[derive(Debug, Clone, PartialEq, Serialize)]
        pub struct CostRates {
            $( $(#[$doc])* pub $name: f64, )*
            /// Where each rate comes from: its catalog source, or "estimate".
            pub sources: BTreeMap<String, String>,
        }

        /// The names of the rates, as catalog keys.
        pub const RATE_NAMES: &[&str] = &[$(stringify!($name)),*];

        impl CostRates {
            fn from_map(cat: &Catalog) -> Result<Self, CostError> {
                let get = |name: &'static str| {
                    cat.rates.get(name).map(|r| r.value).ok_or(CostError::MissingRate { name })
                };
                Ok(CostRates {
                    $( $name: get(stringify!($name))?, )*
                    sources: sources(cat),
                })
            }
        }
    };
}

rates!(
    /// Burdened hand labour, USD/h.
    labour_usd_per_h,
    /// CNC mill with operator, USD/h.
    machine_usd_per_h,
    /// Set-up per mold piece, h.
    machine_setup_h_per_piece,
    /// Roughing removal rate in tooling board (fallback machining time), cm³/min.
    roughing_cm3_per_min,
    /// Finishing area rate (fallback machining time), cm²/min.
    finishing_cm2_per_min,
    /// Stock beyond the part each side (fallback mold stock), mm.
    mold_margin_mm,
    /// Sprue and vent volume per shot as a fraction of the part (fallback).
    sprue_vent_allowance,
    /// Mixed urethane wasted per shot, fraction of the cast mass.
    casting_waste_fraction,
    /// Hand labour per shot, min.
    casting_min_per_shot,
    /// Cure (demold) time per shot, h.
    cure_h_per_shot,
    /// Bench and overhead per mold-hour of cure, USD/h.
    cure_usd_per_h,
    /// Shots a mold set gives before it must be remade.
    mold_life_shots,
    /// Drilling one post-molding hole, s.
    drill_s_per_hole,
    /// Flash and sprue removal per molded part, min.
    flash_min_per_part,
    /// One screw with its nut, s.
    screw_s,
    /// One ball stud, s.
    ball_stud_s,
    /// One cable tie, s.
    tie_s,
    /// One push-rod with its two ball links, s.
    push_rod_s,
    /// Placing one component in its pocket, s.
    place_s,
    /// One hand-soldered joint, s.
    solder_s_per_joint,
    /// Flexing the overmolded joint free, s.
    joint_flex_s,
    /// Ideal time per theoretically necessary part (DFA index), s.
    dfa_ideal_s_per_part,
);

fn sources(cat: &Catalog) -> BTreeMap<String, String> {
    cat.rates
        .values()
        .map(|r| {
            let src = match (&r.provenance.source, r.provenance.estimate) {
                (Some(s), _) if !s.is_empty() => s.clone(),
                _ => "estimate (no source found)".to_string(),
            };
            (r.name.clone(), src)
        })
        .collect()
}

impl CostRates {
    /// The rates of `cat`: every known rate present, no unknown one, each in
    /// its range (the catalog loader already refused negative values).
    pub fn from_catalog(cat: &Catalog) -> Result<Self, CostError> {
        if let Some(unknown) = cat.rates.keys().find(|k| !RATE_NAMES.contains(&k.as_str())) {
            return Err(CostError::UnknownRate {
                name: unknown.clone(),
                known: RATE_NAMES.join(", "),
            });
        }
        let r = Self::from_map(cat)?;
        r.validate()?;
        Ok(r)
    }

    fn validate(&self) -> Result<(), CostError> {
        let at_least = |name, value: f64, lo: f64, allowed| {
            if value >= lo {
                Ok(())
            } else {
                Err(CostError::BadRate {
                    name,
                    value,
                    allowed,
                })
            }
        };
        at_least(
            "mold_life_shots",
            self.mold_life_shots,
            1.0,
            "at least 1 shot",
        )?;
        for (name, v) in [
            ("roughing_cm3_per_min", self.roughing_cm3_per_min),
            ("finishing_cm2_per_min", self.finishing_cm2_per_min),
        ] {
            if v.is_nan() || v <= 0.0 {
                return Err(CostError::BadRate {
                    name,
                    value: v,
                    allowed: "a positive number (it divides the work)",
                });
            }
        }
        for (name, v) in [
            ("sprue_vent_allowance", self.sprue_vent_allowance),
            ("casting_waste_fraction", self.casting_waste_fraction),
        ] {
            if v >= 1.0 {
                return Err(CostError::BadRate {
                    name,
                    value: v,
                    allowed: "a fraction from 0 up to (not including) 1",
                });
            }
        }
        Ok(())
    }

    /// The source of a rate, for the outputs.
    pub fn source(&self, name: &str) -> &str {
        self.sources.get(name).map_or("", String::as_str)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::{load_builtin, parse_catalog};

    #[test]
    fn builtin_rates_are_complete_and_each_has_a_source_or_is_an_estimate() {
        let cat = load_builtin().unwrap();
        let r = CostRates::from_catalog(&cat).unwrap();
        assert_eq!(r.sources.len(), RATE_NAMES.len());
        assert_eq!(r.labour_usd_per_h, 22.0);
        for name in RATE_NAMES {
            assert!(!r.source(name).is_empty(), "{name}");
        }
    }

    #[test]
    fn a_user_rate_overrides_and_an_unknown_or_negative_one_is_named() {
        let mut cat = load_builtin().unwrap();
        let rate = |name: &str, v: &str| {
            format!("[[rate]]\nname = \"{name}\"\nvalue = {v}\nunit = \"USD/h\"\ndescription = \"x\"\nestimate = true\n")
        };
        parse_catalog(&rate("labour_usd_per_h", "30.0"), "u.toml", &mut cat).unwrap();
        assert_eq!(
            CostRates::from_catalog(&cat).unwrap().labour_usd_per_h,
            30.0
        );
        let e = parse_catalog(&rate("machine_usd_per_h", "-5.0"), "u.toml", &mut cat)
            .unwrap_err()
            .to_string();
        assert!(e.contains("machine_usd_per_h") && e.contains("-5"), "{e}");
        parse_catalog(&rate("labor_usd_per_h", "30.0"), "u.toml", &mut cat).unwrap();
        let e = CostRates::from_catalog(&cat).unwrap_err().to_string();
        assert!(
            e.contains("labor_usd_per_h") && e.contains("labour_usd_per_h"),
            "{e}"
        );
    }

    #[test]
    fn a_mold_life_below_one_shot_is_refused() {
        let mut cat = load_builtin().unwrap();
        cat.rates.get_mut("mold_life_shots").unwrap().value = 0.5;
        let e = CostRates::from_catalog(&cat).unwrap_err().to_string();
        assert!(e.contains("mold_life_shots") && e.contains("0.5"), "{e}");
    }
}
