//! `motif export`: a clip as animated glTF (.glb), CSV of world joint positions, or BVH.

use super::{Failure, read_bvh};
use motif_export::{Conversion, Format, Unit};
use motif_motion::Motion;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    pub input: PathBuf,
    #[arg(short, long)]
    pub output: PathBuf,
    /// glb, csv or bvh (default: the output's extension).
    #[arg(long, value_parser = parse_format)]
    pub format: Option<Format>,
    /// The input's length unit, m, dm, cm, mm or in (default: guessed from the skeleton's height).
    #[arg(long, value_parser = parse_unit)]
    pub unit: Option<Unit>,
}

fn parse_format(name: &str) -> Result<Format, String> {
    Format::parse(name).ok_or_else(|| format!("'{name}' is not one of {}", Format::ALL.map(Format::name).join(", ")))
}

fn parse_unit(name: &str) -> Result<Unit, String> {
    Unit::parse(name).ok_or_else(|| format!("'{name}' is not one of {}", Unit::ALL.map(Unit::name).join(", ")))
}

pub fn run(args: Args) -> Result<(), Failure> {
    let format = match args.format {
        Some(format) => format,
        None => {
            let extension = args.output.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default();
            Format::parse(&extension).ok_or_else(|| {
                Failure(format!(
                    "{}: cannot tell the format from the extension '{extension}': name the file .glb, .csv or .bvh, or give --format",
                    args.output.display()
                ))
            })?
        }
    };
    let motion = Motion::from_bvh(&read_bvh(&args.input)?);
    let mut conversion = Conversion::of(&motion);
    let unit = match args.unit {
        Some(unit) => {
            conversion.unit = unit;
            "given"
        }
        None => "guessed from the height",
    };
    let bytes = format.write(&motion, conversion).map_err(|why| Failure(format!("{}: {why}", args.output.display())))?;
    std::fs::write(&args.output, &bytes).map_err(|e| Failure::io(&args.output, e))?;
    let up = ["X", "Y", "Z"][conversion.up_axis];
    let how = match format {
        Format::Bvh => String::new(),
        _ => format!(", {} {unit} ({:.1} units tall), {up} up turned to Y up", conversion.unit.name(), motion.skeleton.height()),
    };
    println!(
        "{}: {}, {} joints, {} frames, {} bytes{how}",
        args.output.display(),
        format.label(),
        motion.skeleton.len(),
        motion.frames(),
        bytes.len()
    );
    Ok(())
}
