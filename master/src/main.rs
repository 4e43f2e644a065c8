//! `dp-master` command line.
fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("info") => {
            let fmu = dp_master::fmi::Fmu::load(&args[1])?;
            println!(
                "{} ({} variables)",
                fmu.md.model_identifier,
                fmu.md.variables.len()
            );
            Ok(())
        }
        _ => anyhow::bail!("usage: dp-master info FMU"),
    }
}
