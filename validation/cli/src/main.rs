fn main() {
    std::process::exit(latcon_cli::cli::main());
}
