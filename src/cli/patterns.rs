//! `hopdrone patterns …`: generate codes and inspect pattern files.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;

use hopdrone::grid::GridSize;
use hopdrone::hopfield::codebook::{self, analyze, default_radius, CodebookConfig};
use hopdrone::hopfield::PatternSet;

#[derive(clap::Subcommand, Debug)]
pub enum Command {
    /// Generate a pattern set as a code: far apart in every rotation, balanced black/white.
    Generate(GenerateArgs),
    /// Print each pattern as a grid, the minimum distances and the ambiguous rotations.
    Show(ShowArgs),
}

#[derive(clap::Args, Debug)]
pub struct GenerateArgs {
    /// Number of patterns.
    #[arg(long, default_value_t = 10)]
    count: usize,
    /// Data cells, ROWSxCOLS.
    #[arg(long, default_value = "10x10")]
    grid: GridSize,
    /// Seed: the same seed gives the same set on every machine.
    #[arg(long, default_value_t = 7)]
    seed: u64,
    /// Local-search moves (more can find a larger minimum distance).
    #[arg(long, default_value_t = 400_000)]
    iterations: u64,
    /// Uniformly random patterns without any distance check (as the paper drew them).
    #[arg(long)]
    random: bool,
    /// Output file (TOML); printed to stdout when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
pub struct ShowArgs {
    /// Pattern file (TOML); `builtin` shows the built-in set.
    file: String,
    /// Rejection radius used to flag ambiguous rotations (default: derived from the set).
    #[arg(long)]
    radius: Option<usize>,
}

pub fn run(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::Generate(a) => generate(a),
        Command::Show(a) => show(a),
    }
}

fn generate(a: GenerateArgs) -> anyhow::Result<ExitCode> {
    let start = Instant::now();
    let set = if a.random {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(a.seed);
        PatternSet::from_grids(codebook::random_patterns(a.grid, a.count, &mut rng))?
    } else {
        let mut cfg = CodebookConfig::new(a.grid, a.count, a.seed);
        cfg.iterations = a.iterations;
        PatternSet::generate(&cfg)?
    };
    let rep = analyze(&set.grids());
    eprintln!(
        "{} patterns of {}: minimum distance {} over all rotations (to any inverse: {}), {:.2} s",
        set.len(),
        set.size,
        rep.min_distance,
        rep.min_to_inverse,
        start.elapsed().as_secs_f64()
    );
    let text = set.to_toml_string();
    match a.output {
        Some(path) => {
            std::fs::write(&path, text)
                .with_context(|| format!("cannot write the pattern file {}", path.display()))?;
            eprintln!("wrote {}", path.display());
        }
        None => print!("{text}"),
    }
    Ok(ExitCode::SUCCESS)
}

fn show(a: ShowArgs) -> anyhow::Result<ExitCode> {
    let set = if a.file == "builtin" {
        PatternSet::builtin()
    } else {
        PatternSet::load(std::path::Path::new(&a.file))?
    };
    let rep = analyze(&set.grids());
    let radius = a.radius.unwrap_or_else(|| default_radius(rep.min_distance));
    println!("{} patterns of {} (# black, . white)", set.len(), set.size);
    for (i, p) in set.patterns.iter().enumerate() {
        println!("\n[{i}] {}  ({} white cells)", p.name, p.grid.count_white());
        println!("{}", p.grid);
    }
    println!();
    println!("minimum distance over all rotations: {}", rep.min_distance);
    if let Some(d) = rep.min_unrotated {
        println!("minimum distance between patterns as printed: {d}");
    }
    println!(
        "minimum distance to any inverted pattern or rotation: {}",
        rep.min_to_inverse
    );
    println!("rejection radius: {radius}");
    println!("\nnearest other codeword (pattern@degrees):");
    for p in 0..set.len() {
        let row: Vec<String> = rep
            .neighbours
            .iter()
            .filter(|n| n.of.pattern == p)
            .map(|n| {
                format!(
                    "{:>3}° → {}@{} d={}",
                    90 * n.of.rotation as u32,
                    set.patterns[n.nearest.pattern].name,
                    90 * n.nearest.rotation as u32,
                    n.distance
                )
            })
            .collect();
        println!("  {:<8} {}", set.patterns[p].name, row.join("   "));
    }
    let ambiguous: Vec<_> = rep
        .neighbours
        .iter()
        .filter(|n| n.distance <= radius)
        .collect();
    if ambiguous.is_empty() {
        println!(
            "\nno ambiguous rotations: every codeword is more than {radius} bits from every other"
        );
    } else {
        println!("\nambiguous (another codeword within the radius {radius}):");
        for n in ambiguous {
            println!(
                "  {}@{}° is {} bits from {}@{}°",
                set.patterns[n.of.pattern].name,
                90 * n.of.rotation as u32,
                n.distance,
                set.patterns[n.nearest.pattern].name,
                90 * n.nearest.rotation as u32
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
