fn main() {
    std::process::exit(latcon_validation::cli::main());
}
