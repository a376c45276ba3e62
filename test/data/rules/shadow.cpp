// Input for the edit rules' test: declarations that, moved elsewhere, would hide another name.
int level = 0;

int hide(int n) {
  int total = 0;
  for (int i = 0; i < n; ++i) {
    total += i;
  }
  if (total > 0) {
    int n = 2;
    total -= n;
  }
  {
    int level = 1;
    total *= level;
  }
  total += level;
  return total;
}
