//! `tmf` command-line tool (placeholder while the CLI is being written).
fn main() {
    println!("tmf");
}
