// Golden input for kf-index: a class template over a dependent base. Its statements are indexed
// as written; those that reach the base's members by names resolved only at instantiation
// (Base::size_, this->total_) need `this`; the local ones do not.
template <typename T>
struct Base {
  T size_ = 0;
};

template <typename T>
struct Counter : Base<T> {
  T total_ = 0;
  T add(T v) {
    T doubled = v + v;
    Base<T>::size_ += 1;
    this->total_ += doubled;
    return doubled;
  }
};

int use() { return Counter<int>().add(2); }
