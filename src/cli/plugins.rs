//! `clamp plugins [--json]`.

use std::process::ExitCode;

use clamp::api::registry::PluginKind;
use clamp::api::Result;

/// Arguments of `clamp plugins`.
#[derive(clap::Args)]
pub struct Args {
    /// Print the listing as JSON.
    #[arg(long)]
    json: bool,
}

/// List every plugin.
pub fn run(args: Args) -> Result<ExitCode> {
    let registry = clamp::registry()?;
    let listing = registry.listing();
    if args.json {
        let text = serde_json::to_string_pretty(&listing).expect("listing serialises");
        println!("{text}");
        return Ok(ExitCode::SUCCESS);
    }
    let name_w = listing.iter().map(|p| p.name.len()).max().unwrap_or(0);
    let param_w = listing
        .iter()
        .flat_map(|p| p.params.iter().map(|q| q.name.len()))
        .max()
        .unwrap_or(0);
    let type_w = listing
        .iter()
        .flat_map(|p| p.params.iter().map(|q| q.ty.len()))
        .max()
        .unwrap_or(0);
    for kind in PluginKind::ALL {
        let of_kind: Vec<_> = listing.iter().filter(|p| p.kind == kind).collect();
        if of_kind.is_empty() {
            continue;
        }
        println!("{kind}:");
        for p in of_kind {
            println!("  {:<name_w$}  {}", p.name, p.summary);
            for q in &p.params {
                println!(
                    "      {:<param_w$}  {:<type_w$}  default {:<10} {}",
                    q.name, q.ty, q.default, q.doc
                );
            }
        }
        println!();
    }
    Ok(ExitCode::SUCCESS)
}
