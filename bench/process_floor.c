/* The floor of a process of mlpv (bench_plots): a program that links the libraries the
 * command links (its NEEDED list, each kept: --no-as-needed) and does nothing. Its
 * time is exec, the dynamic loader's mapping and relocation, the libraries' constructors
 * (OpenBLAS's start-up among them) and exit: what no change inside mlpv can cut. */
int main(void)
{
    return 0;
}
