//! `ferrolink`: the command-line tool with the library's block kinds. Everything is in
//! the library (`ferrolink_tools`), so a user's crate gets the same tool with its own
//! kinds through `ferrolink_tools::main_with`.

fn main() -> std::process::ExitCode {
    ferrolink_tools::main()
}
