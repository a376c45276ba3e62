// Input for the edit rules' test: two templates whose parameters Clang spells alike by position.
template <typename T>
T first(T a) {
  T r = a;
  r += a;
  return r;
}

template <typename U>
U second(U a) {
  U r = a;
  r -= a;
  return r;
}

int use() { return first(1) + second(2); }
