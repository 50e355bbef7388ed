fn main() {
    println!("aag");
}
