//! `spacewise config`: print every threshold of a preset as TOML.

use super::preset::PresetArg;
use super::print::out;
use anyhow::Result;
use clap::Args;
use spacewise_pipeline::Config;

/// The arguments of `spacewise config`.
#[derive(Args)]
pub struct ConfigArgs {
    #[arg(long, value_enum, default_value_t = PresetArg::Default)]
    preset: PresetArg,
}

/// Runs `spacewise config`.
pub fn run(a: &ConfigArgs) -> Result<()> {
    out!("{}", Config::preset(a.preset.into()).to_toml());
    Ok(())
}
