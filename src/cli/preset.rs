//! The `--preset` value shared by `reconstruct`, `benchmark` and `config`.

use clap::ValueEnum;
use spacewise_pipeline::Preset;

/// A parameter set on the command line: `default` (measures) or `thesis` (Table 4.2 exactly).
#[derive(Clone, Copy, ValueEnum)]
pub enum PresetArg {
    Default,
    Thesis,
}

impl From<PresetArg> for Preset {
    fn from(p: PresetArg) -> Preset {
        match p {
            PresetArg::Default => Preset::Default,
            PresetArg::Thesis => Preset::Thesis,
        }
    }
}
