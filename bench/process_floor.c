/* The floor of a process of mlpv (bench_plots): a program that links the libraries the
 * command links (its NEEDED list, each kept: --no-as-needed) and does nothing. Its
 * time is exec, the dynamic loader's mapping and relocation, the libraries' constructors
 * and exit: what no change inside mlpv can cut (BLAS, LAPACK and CSDP are loaded at their
 * first call, so they are not part of it). */
int main(void)
{
    return 0;
}
