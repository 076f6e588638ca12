//! `ferrolink-st`: the whole ferrolink CLI, with this crate's kinds beside the library's.

fn main() -> std::process::ExitCode {
    ferrolink_tools::main_with(ferrolink_custom_block::KINDS)
}
