// Input for tools/long_functions.py's tests: one function of 81 lines and one constructor of
// 61, each one line over its limit (80 and 60), beside short ones, a class with an initializer
// list in braces, and comments and strings holding braces the scan must not count.
#include <string>

namespace fixture {

int short_function(int x) { return x + 1; }

int eighty_one_lines(int x) {  // line 1 of 81
  x += 0;  // { a brace in a comment
  x += 1;  // { a brace in a comment
  x += 2;  // { a brace in a comment
  x += 3;  // { a brace in a comment
  x += 4;  // { a brace in a comment
  x += 5;  // { a brace in a comment
  x += 6;  // { a brace in a comment
  x += 7;  // { a brace in a comment
  x += 8;  // { a brace in a comment
  x += 9;  // { a brace in a comment
  x += 10;  // { a brace in a comment
  x += 11;  // { a brace in a comment
  x += 12;  // { a brace in a comment
  x += 13;  // { a brace in a comment
  x += 14;  // { a brace in a comment
  x += 15;  // { a brace in a comment
  x += 16;  // { a brace in a comment
  x += 17;  // { a brace in a comment
  x += 18;  // { a brace in a comment
  x += 19;  // { a brace in a comment
  x += 20;  // { a brace in a comment
  x += 21;  // { a brace in a comment
  x += 22;  // { a brace in a comment
  x += 23;  // { a brace in a comment
  x += 24;  // { a brace in a comment
  x += 25;  // { a brace in a comment
  x += 26;  // { a brace in a comment
  x += 27;  // { a brace in a comment
  x += 28;  // { a brace in a comment
  x += 29;  // { a brace in a comment
  x += 30;  // { a brace in a comment
  x += 31;  // { a brace in a comment
  x += 32;  // { a brace in a comment
  x += 33;  // { a brace in a comment
  x += 34;  // { a brace in a comment
  x += 35;  // { a brace in a comment
  x += 36;  // { a brace in a comment
  x += 37;  // { a brace in a comment
  x += 38;  // { a brace in a comment
  x += 39;  // { a brace in a comment
  x += 40;  // { a brace in a comment
  x += 41;  // { a brace in a comment
  x += 42;  // { a brace in a comment
  x += 43;  // { a brace in a comment
  x += 44;  // { a brace in a comment
  x += 45;  // { a brace in a comment
  x += 46;  // { a brace in a comment
  x += 47;  // { a brace in a comment
  x += 48;  // { a brace in a comment
  x += 49;  // { a brace in a comment
  x += 50;  // { a brace in a comment
  x += 51;  // { a brace in a comment
  x += 52;  // { a brace in a comment
  x += 53;  // { a brace in a comment
  x += 54;  // { a brace in a comment
  x += 55;  // { a brace in a comment
  x += 56;  // { a brace in a comment
  x += 57;  // { a brace in a comment
  x += 58;  // { a brace in a comment
  x += 59;  // { a brace in a comment
  x += 60;  // { a brace in a comment
  x += 61;  // { a brace in a comment
  x += 62;  // { a brace in a comment
  x += 63;  // { a brace in a comment
  x += 64;  // { a brace in a comment
  x += 65;  // { a brace in a comment
  x += 66;  // { a brace in a comment
  x += 67;  // { a brace in a comment
  x += 68;  // { a brace in a comment
  x += 69;  // { a brace in a comment
  x += 70;  // { a brace in a comment
  x += 71;  // { a brace in a comment
  x += 72;  // { a brace in a comment
  x += 73;  // { a brace in a comment
  x += 74;  // { a brace in a comment
  x += 75;  // { a brace in a comment
  x += 76;  // { a brace in a comment
  x += 77;  // { a brace in a comment
  x += 78;  // { a brace in a comment
}

struct Widget {
  int a, b;
  std::string s;
  Widget(int x) : a{x}, b(x) {  // line 1 of 61
    s += "{";  // 0
    s += "{";  // 1
    s += "{";  // 2
    s += "{";  // 3
    s += "{";  // 4
    s += "{";  // 5
    s += "{";  // 6
    s += "{";  // 7
    s += "{";  // 8
    s += "{";  // 9
    s += "{";  // 10
    s += "{";  // 11
    s += "{";  // 12
    s += "{";  // 13
    s += "{";  // 14
    s += "{";  // 15
    s += "{";  // 16
    s += "{";  // 17
    s += "{";  // 18
    s += "{";  // 19
    s += "{";  // 20
    s += "{";  // 21
    s += "{";  // 22
    s += "{";  // 23
    s += "{";  // 24
    s += "{";  // 25
    s += "{";  // 26
    s += "{";  // 27
    s += "{";  // 28
    s += "{";  // 29
    s += "{";  // 30
    s += "{";  // 31
    s += "{";  // 32
    s += "{";  // 33
    s += "{";  // 34
    s += "{";  // 35
    s += "{";  // 36
    s += "{";  // 37
    s += "{";  // 38
    s += "{";  // 39
    s += "{";  // 40
    s += "{";  // 41
    s += "{";  // 42
    s += "{";  // 43
    s += "{";  // 44
    s += "{";  // 45
    s += "{";  // 46
    s += "{";  // 47
    s += "{";  // 48
    s += "{";  // 49
    s += "{";  // 50
    s += "{";  // 51
    s += "{";  // 52
    s += "{";  // 53
    s += "{";  // 54
    s += "{";  // 55
    s += "{";  // 56
    s += "{";  // 57
    s += "{";  // 58
  }
  Widget() : a{0}, b{0} {}
};

}  // namespace fixture
